# The supervisor: mode state machine, limiters, safe state, miss policy.
# Pure C++: links the config schema and the law registry (controller/), never
# Fast DDS (services/ owns it).
add_library(ehs_supervisor STATIC
  current_saturation.cpp
  fallback_position_hold.cpp
  loop_watchdog.cpp
  measurement_monitor.cpp
  command_log.cpp
  command_sender.cpp
  command_source.cpp
  mode.cpp
  mode_machine.cpp
  pressure_limiter.cpp
  request_validator.cpp
  slew_rate_limiter.cpp
  stroke_limiter.cpp
  supervisor.cpp
  rig_supervisor.cpp
  supervisor_config_check.cpp
  transition_table.cpp
)
target_include_directories(ehs_supervisor PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(ehs_supervisor PUBLIC ehs_proto ehs_config PRIVATE ehs_controller ehs_warnings)
