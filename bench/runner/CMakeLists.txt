# The episode runner behind `semsafe run` and the benchmarks: teleoperator, closed loop, logs.
semsafe_library(semsafe_runner
  SOURCES teleoperator.cpp operator_factory.cpp case_pipeline.cpp episode_log.cpp ground_truth_objects.cpp ground_truth_context.cpp violations.cpp episode.cpp batch.cpp reports.cpp benchmarks.cpp
  DEPS semsafe_robot semsafe_filter semsafe_envelopes semsafe_llm semsafe_render semsafe_perception)
