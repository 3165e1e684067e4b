ehs_add_test(controller_tests
  SOURCES
    reduced_model_test.cpp
    parameter_projection_test.cpp
    estimator_observer_test.cpp
    pid_controller_test.cpp
    adaptive_robust_controller_test.cpp
    control_law_suite_test.cpp
    reference_and_filter_test.cpp
  LIBS ehs_controller ehs_plant_sim ehs_config
  LABELS unit)

# The control law must stay middleware-free (style lesson 1).
get_target_property(ehs_controller_links ehs_controller LINK_LIBRARIES)
foreach(lib ${ehs_controller_links})
  if(lib MATCHES "fastrtps|fastcdr")
    message(FATAL_ERROR "ehs_controller must not link Fast DDS (found ${lib})")
  endif()
endforeach()
