semsafe_gtest(robot_tests
  SOURCES mujoco_backend_test.cpp backend_config_test.cpp
  DEPS semsafe_robot)
