# tests/filter/safety/: the safety filter's behaviour in kinematic rollouts (no simulator).
if(TARGET semsafe_filter)
  semsafe_gtest(test_safety_filter
    SOURCES test_forward_invariance.cpp test_filter_behaviour.cpp test_caution_and_rotation.cpp
            test_filter_settings.cpp test_semantic_adapter.cpp test_diff_ik.cpp
    DEPS semsafe_filter
    TIMEOUT 120)
endif()
