ehs_add_test(sim_tests
  SOURCES closed_loop_test.cpp determinism_test.cpp lyapunov_test.cpp
  LIBS ehs_sim_core ehs_config
  LABELS unit)

# The CLI through its real command line: exit codes and messages.
add_test(NAME ehs_sim_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ehs_sim_cli_test.sh $<TARGET_FILE:ehs-sim>
  $<TARGET_FILE:ehs-report>)
set_tests_properties(ehs_sim_cli PROPERTIES LABELS unit TIMEOUT 300)
