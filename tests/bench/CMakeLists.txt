# rig_bench and the floor through their command line (multi-process, short).
if(TARGET rig_bench)
  add_test(NAME rig_bench_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rig_bench_cli_test.sh
    $<TARGET_FILE:rig_bench>)
  set_tests_properties(rig_bench_cli PROPERTIES LABELS integration TIMEOUT 300)
endif()
