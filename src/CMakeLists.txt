# src/: core utilities, simulation, rendering, robot backends and perception.
semsafe_library(semsafe_core
  SOURCES core/io.cpp
  DEPS nlohmann_json::nlohmann_json)
