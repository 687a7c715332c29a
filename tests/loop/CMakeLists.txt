# tests/loop/: the control loop (src/loop) on a kinematic backend, with and without a filter.
semsafe_gtest(test_control_loop
  SOURCES control_loop_test.cpp
  DEPS semsafe_loop)
