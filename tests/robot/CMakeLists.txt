semsafe_gtest(robot_tests
  SOURCES mujoco_backend_test.cpp backend_config_test.cpp
  DEPS semsafe_robot)
if(TARGET semsafe_franka)
  target_compile_definitions(robot_tests PRIVATE SEMSAFE_HAVE_LIBFRANKA)
endif()
