# bench_filter: one full safety-filter step (FK, sphere Jacobians, barrier rows with pruning, QP
# build, solve, sampling correction) in the laptop_books scene with a cup of water, at states
# recorded along an adversarial filtered trajectory.
if(TARGET semsafe_filter AND TARGET semsafe_sim)
  semsafe_benchmark(bench_filter SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_filter.cpp DEPS semsafe_filter semsafe_sim)
endif()
