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
