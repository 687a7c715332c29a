# Deterministic mutation fuzzing of every file loader (scene, run configuration, held-object
# catalogue, dataset metadata) and of the LLM answer parser; bounded to well under a minute.
semsafe_gtest(loader_fuzz_tests
  SOURCES loader_fuzz_test.cpp mutator.cpp
  DEPS semsafe_runner semsafe_perception semsafe_sim semsafe_llm ${OpenCV_LIBS}
  TIMEOUT 120
  LABELS fuzz)
