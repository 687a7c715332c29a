semsafe_gtest(sim_tests
  SOURCES fr3_model_test.cpp scene_test.cpp primitive_test.cpp scene_validation_test.cpp held_object_test.cpp
  DEPS semsafe_sim semsafe_robot)

# The filter's analytic kinematics against the MJCF model (lives here: it needs the simulator).
semsafe_gtest(kinematics_vs_mujoco_tests
  SOURCES kinematics_vs_mujoco_test.cpp
  DEPS semsafe_sim semsafe_kinematics)
