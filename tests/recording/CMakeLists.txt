ehs_add_test(recording_test
  SOURCES
    corruption_test.cpp
    flush_policy_test.cpp
    format_test.cpp
    recording_test_support.cpp
    round_trip_test.cpp
    truncation_test.cpp
  LIBS ehs_recording
  LABELS unit)

ehs_add_test(recording_report_test
  SOURCES report_test.cpp recording_test_support.cpp
  LIBS ehs_report_core ehs_sim_recording ehs_sim_core ehs_config
  LABELS unit)

# ehs-report through its real command line, on recordings of real ehs-sim runs.
add_executable(make_sim_recording make_sim_recording.cpp)
target_link_libraries(make_sim_recording PRIVATE ehs_sim_recording ehs_sim_core ehs_config ehs_warnings)
add_test(NAME ehs_report_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ehs_report_cli_test.sh $<TARGET_FILE:ehs-report>
          $<TARGET_FILE:make_sim_recording>)
set_tests_properties(ehs_report_cli PROPERTIES LABELS unit TIMEOUT 300)
