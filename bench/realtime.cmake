# Real-time layer: cost of one 1 kHz tick (handoff, interpolation, shaping, watchdog) and its parts.
semsafe_benchmark(bench_realtime SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_realtime.cpp DEPS semsafe_realtime)
