# Render throughput: frames per second at 640x480 (RGB + depth + segmentation), headless OSMesa.
semsafe_benchmark(bench_render SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_render.cpp DEPS semsafe_render)
