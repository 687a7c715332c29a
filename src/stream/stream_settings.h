// Settings of the stream operator (commands over a ZeroMQ socket from another process): where it
// listens, how long a step waits for a command, and how old a command may be. Read from the
// "stream" section of a run configuration (bench/runner/episode.h) or set by the CLI.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace semsafe::stream {

struct StreamSettings {
  // A ZeroMQ endpoint to bind: "ipc:///path" or "tcp://127.0.0.1:PORT" ("tcp://127.0.0.1:*" picks a
  // free port). Empty: ipc:///tmp/semsafe-<pid>.sock.
  std::string endpoint;
  // Each step waits this long for a valid command; none in time (silence, or only rejected
  // messages) makes the step a stop. Lock-step with the client: the simulation runs at its pace.
  double timeout_s = 0.5;
  // The first command may take longer (the client is started after the episode).
  double first_timeout_s = 30.0;
  // After a timeout the client is taken as gone: each later step waits only this long (0: a poll),
  // so an episode whose client died decelerates and runs out its steps at rest without hanging.
  // A valid command resumes normal waiting.
  double idle_wait_s = 0.0;
  // Oldest accepted command: receiver's CLOCK_MONOTONIC minus the sender's t_send_s, both on this
  // host. <= 0: not checked (a sender on another host, whose clock is not comparable).
  double max_age_s = 0.1;
  // A t_send_s further than this in the receiver's future is refused (clocks not comparable).
  double future_tolerance_s = 0.01;
};

// Reads {"endpoint", "timeout_s", "first_timeout_s", "idle_wait_s", "max_age_s",
// "future_tolerance_s"} over defaults; throws robot::ConfigError("<where>: <field>: ...").
StreamSettings parse_stream_settings(const nlohmann::json& j, const std::string& where,
                                     const StreamSettings& defaults = {});
nlohmann::json to_json(const StreamSettings& s);

// The endpoint to bind for s (the default one filled in for this process).
std::string resolved_endpoint(const StreamSettings& s);

}  // namespace semsafe::stream
