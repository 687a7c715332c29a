semsafe_gtest(core_key_check_tests
  SOURCES key_check_test.cpp
  DEPS semsafe_core)
