# tests/perception/: RGB-D dataset reading, map building, superquadric envelopes, metrics.
if(NOT TARGET semsafe_perception)
  return()
endif()
semsafe_gtest(perception_tests
  SOURCES
    superquadric_fit_test.cpp
    part_split_test.cpp
    point_cloud_test.cpp
    object_map_test.cpp
    dataset_reader_test.cpp
    map_io_test.cpp
    metrics_test.cpp
  DEPS semsafe_perception
  TIMEOUT 60)
