# bench_llm: offline synthesis of a cluttered 17-object scene, and the OpenAI client against the
# local fake server with an artificial model latency (multi-prompt, k = 5, many requests in flight).
semsafe_benchmark(bench_llm
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_llm.cpp
  DEPS semsafe_llm semsafe_llm_fake_server)
