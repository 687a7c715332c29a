# filter/: the dense QP solver, the barrier library and the CBF-QP safety filter.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/qp/CMakeLists.txt)
  add_subdirectory(qp)
endif()

# FR3 forward kinematics and point Jacobians (allocation-free).
semsafe_library(semsafe_kinematics
  SOURCES kinematics/fr3_kinematics.cpp
  DEPS semsafe_core Eigen3::Eigen)

# Barrier library: one class per CBF kind appending rows a'u >= b to a preallocated row set.
semsafe_library(semsafe_barriers
  SOURCES
    barriers/class_k.cpp
    barriers/constraint_rows.cpp
    barriers/robot_spheres.cpp
    barriers/barrier.cpp
    barriers/clearance_inflation.cpp
    barriers/semantic_barrier.cpp
    barriers/environment_collision_barrier.cpp
    barriers/self_collision_barrier.cpp
    barriers/joint_position_barrier.cpp
    barriers/joint_velocity_bounds.cpp
  DEPS semsafe_kinematics semsafe_geometry)

# The CBF-QP safety filter, its settings, the semantic-context adapter and differential IK.
if(TARGET semsafe_qp AND TARGET semsafe_envelopes)
  semsafe_library(semsafe_filter
    SOURCES filter_settings.cpp qp_builder.cpp safety_filter.cpp semantic_adapter.cpp diff_ik.cpp
            tracking_monitor.cpp
    DEPS semsafe_barriers semsafe_qp semsafe_envelopes semsafe_context nlohmann_json::nlohmann_json)
endif()
