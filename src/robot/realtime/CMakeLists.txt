# The real-time layer between the safety filter and a 1 kHz joint-velocity interface (the FR3 or
# MuJoCo at 1 kHz). Independent of libfranka; header types come from robot/robot_backend.h.
semsafe_library(semsafe_realtime
  SOURCES realtime_config.cpp velocity_shaper.cpp realtime_layer.cpp filter_runner.cpp
          log_writer.cpp shaped_backend.cpp
  DEPS semsafe_core nlohmann_json::nlohmann_json Threads::Threads)
