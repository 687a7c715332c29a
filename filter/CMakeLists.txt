# filter/: the dense QP solver, the barrier library and the CBF-QP safety filter.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/qp/CMakeLists.txt)
  add_subdirectory(qp)
endif()

# FR3 forward kinematics and point Jacobians (allocation-free).
semsafe_library(semsafe_kinematics
  SOURCES kinematics/fr3_kinematics.cpp
  DEPS semsafe_core Eigen3::Eigen)
