# src/: core utilities, simulation, rendering, robot backends and perception.
semsafe_library(semsafe_core
  SOURCES core/io.cpp core/fr3_spec.cpp
  DEPS nlohmann_json::nlohmann_json)

# Shared geometry: superquadrics (used by perception and by the filter).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/geometry/superquadric.cpp)
  semsafe_library(semsafe_geometry
    SOURCES geometry/superquadric.cpp
    DEPS Eigen3::Eigen)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/perception/CMakeLists.txt)
  add_subdirectory(perception)
endif()
