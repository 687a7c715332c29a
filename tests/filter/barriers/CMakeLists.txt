semsafe_gtest(test_barriers
  SOURCES test_class_k.cpp test_constraint_rows.cpp test_semantic_barrier.cpp
          test_environment_collision_barrier.cpp test_self_collision_barrier.cpp
          test_joint_limits.cpp test_clearance_inflation.cpp
  DEPS semsafe_barriers)
