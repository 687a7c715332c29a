semsafe_gtest(sim_tests
  SOURCES fr3_model_test.cpp scene_test.cpp primitive_test.cpp
  DEPS semsafe_sim semsafe_robot)
