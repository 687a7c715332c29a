# Commands over a socket: the stream operator (ZeroMQ REP, protocol in PROTOCOL.md). The filter and
# loop targets it links are defined after src/ (names resolve when the build is generated).
find_package(cppzmq REQUIRED)   # cppzmq-dev (headers) over libzmq3-dev
semsafe_library(semsafe_stream
  SOURCES protocol.cpp stream_settings.cpp stream_operator.cpp
  DEPS semsafe_core semsafe_robot semsafe_filter semsafe_loop cppzmq spdlog::spdlog nlohmann_json::nlohmann_json)
