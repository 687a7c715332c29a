semsafe_gtest(render_tests
  SOURCES renderer_test.cpp dataset_test.cpp
  DEPS semsafe_render)
