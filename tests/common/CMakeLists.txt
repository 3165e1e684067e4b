# common/: helpers every part shares.
ehs_add_test(common_tests
  SOURCES number_text_test.cpp
  LIBS ehs_common
  LABELS unit)
