# run/: the shared run vocabulary (tracking metrics).
ehs_add_test(run_tests
  SOURCES tracking_metrics_test.cpp
  LIBS ehs_run
  LABELS unit)
