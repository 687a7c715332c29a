# tests/geometry/: the superquadric shared by perception and the filter.
if(TARGET semsafe_geometry)
  semsafe_gtest(test_superquadric SOURCES test_superquadric.cpp DEPS semsafe_geometry)
endif()
