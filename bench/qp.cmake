# Dense QP solver: median solve time for filter-shaped problems (n = 7, m = 20/40/80), cold and warm.
semsafe_benchmark(bench_qp SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_qp.cpp DEPS semsafe_qp)
