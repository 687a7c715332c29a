# tests/filter/qp: the dense QP solver's specification tests.

# The shared problem catalogue and the solver-independent KKT / brute-force checkers.
add_library(semsafe_qp_test_support STATIC qp_problem_catalogue.cpp qp_kkt_checker.cpp)
target_link_libraries(semsafe_qp_test_support PUBLIC semsafe_qp Eigen3::Eigen)
target_include_directories(semsafe_qp_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)

semsafe_gtest(qp_tests
  SOURCES
    dense_qp_kkt_test.cpp
    dense_qp_catalogue_test.cpp
    dense_qp_behaviour_test.cpp
    dense_qp_warm_start_test.cpp
  DEPS semsafe_qp_test_support semsafe_qp
  TIMEOUT 60)

# The no-allocation proof: a private copy of the solver sources (and the catalogue) compiled with
# EIGEN_RUNTIME_NO_MALLOC, so that every Eigen allocation in the solve path is checked, and with
# asserts on (Eigen reports a forbidden allocation through eigen_assert). semsafe_qp itself stays
# free of the define: mixing the define across translation units of one program would give two
# definitions of Eigen's inline allocator.
get_target_property(semsafe_qp_sources semsafe_qp SOURCES)
get_target_property(semsafe_qp_dir semsafe_qp SOURCE_DIR)
list(TRANSFORM semsafe_qp_sources PREPEND ${semsafe_qp_dir}/)
semsafe_gtest(qp_no_alloc_tests
  SOURCES dense_qp_no_alloc_test.cpp qp_problem_catalogue.cpp ${semsafe_qp_sources}
  DEPS Eigen3::Eigen
  TIMEOUT 60)
target_include_directories(qp_no_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(qp_no_alloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(qp_no_alloc_tests PRIVATE -UNDEBUG)
