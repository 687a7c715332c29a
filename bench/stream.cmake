# bench_stream: round trip of a command over the stream socket (REQ client -> StreamOperator ->
# diff IK -> semantic filter -> reply) at 45 Hz and 1 kHz pacing, median and p99.
if(TARGET semsafe_stream AND TARGET semsafe_filter AND TARGET semsafe_sim)
  semsafe_benchmark(bench_stream SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_stream.cpp DEPS semsafe_stream semsafe_filter semsafe_sim)
endif()
