semsafe_gtest(runner_tests
  SOURCES teleoperator_test.cpp episode_test.cpp
  DEPS semsafe_runner
  TIMEOUT 300)
