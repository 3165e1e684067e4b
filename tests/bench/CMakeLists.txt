if(TARGET ehs_bench_proc)
  ehs_add_test(bench_proc_stats_test
    SOURCES proc_stats_test.cpp
    LIBS ehs_bench_proc
    LABELS unit)
endif()

# rig_bench and the floor through their command line (multi-process, short).
if(TARGET rig_bench)
  add_test(NAME rig_bench_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rig_bench_cli_test.sh
    $<TARGET_FILE:rig_bench>)
  set_tests_properties(rig_bench_cli PROPERTIES LABELS integration TIMEOUT 300)
endif()

# bench/recording/recording_size.py (the recording size breakdown of
# docs/benchmarks.md) against a real ehs-sim file, with the venv's official reader.
add_test(NAME bench_recording_size
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recording_size_test.sh ${CMAKE_BINARY_DIR}/venv/bin/python3
          $<TARGET_FILE:ehs-sim> ${EHS_CONFIG_DIR} ${PROJECT_SOURCE_DIR}/bench/recording/recording_size.py)
set_tests_properties(bench_recording_size PROPERTIES LABELS unit TIMEOUT 300)

# bench/recording/recorder_run.sh (the recorder's CPU and RSS and the timed
# ehs-report metrics of docs/benchmarks.md) through a 2 s lockstep rig, domain 222.
add_test(NAME bench_recorder_run
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recorder_run_test.sh ${CMAKE_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/bench/recording/recorder_run.sh 222)
set_tests_properties(bench_recorder_run PROPERTIES LABELS integration TIMEOUT 300)
