ehs_add_test(supervisor_test
  SOURCES
    transition_table_test.cpp
    limiters_test.cpp
    supervisor_scenario_test.cpp
    supervisor_property_test.cpp
    supervisor_config_test.cpp
    rig_supervisor_test.cpp
    loop_watchdog_test.cpp
    plant_restart_test.cpp
  LIBS ehs_supervisor
  LABELS unit)
# The docs test compares docs/supervisor.md with the declared table.
target_compile_definitions(supervisor_test PRIVATE EHS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Its own executable: it replaces the global operator new to count allocations.
ehs_add_test(supervisor_steady_step_test
  SOURCES supervisor_steady_step_test.cpp
  LIBS ehs_supervisor
  LABELS unit)
