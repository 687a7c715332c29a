# tests/filter/safety/: the safety filter's behaviour in kinematic rollouts (no simulator).
if(TARGET semsafe_filter)
  semsafe_gtest(test_safety_filter
    SOURCES test_forward_invariance.cpp test_filter_behaviour.cpp test_caution_and_rotation.cpp
            test_filter_settings.cpp test_semantic_adapter.cpp test_diff_ik.cpp test_tracking_monitor.cpp
            test_acceleration_box.cpp
    DEPS semsafe_filter
    TIMEOUT 120)

  # The no-allocation proof: a private copy of every library source of the filter step compiled
  # with EIGEN_RUNTIME_NO_MALLOC and asserts on (the define must not mix with the normal libraries
  # in one program, so nothing links them).
  set(no_alloc_sources "")
  foreach(lib semsafe_filter semsafe_barriers semsafe_kinematics semsafe_geometry semsafe_qp
              semsafe_envelopes semsafe_context semsafe_core)
    get_target_property(lib_sources ${lib} SOURCES)
    get_target_property(lib_dir ${lib} SOURCE_DIR)
    list(TRANSFORM lib_sources PREPEND ${lib_dir}/)
    list(APPEND no_alloc_sources ${lib_sources})
  endforeach()
  semsafe_gtest(test_safety_filter_no_alloc
    SOURCES test_no_allocation.cpp ${no_alloc_sources}
    DEPS Eigen3::Eigen nlohmann_json::nlohmann_json
    TIMEOUT 120)
  target_include_directories(test_safety_filter_no_alloc PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(test_safety_filter_no_alloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(test_safety_filter_no_alloc PRIVATE -UNDEBUG)
endif()
