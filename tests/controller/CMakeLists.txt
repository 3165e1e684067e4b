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

