// An operator whose commands come from another process over a ZeroMQ REP socket (protocol:
// src/stream/PROTOCOL.md). REP because every command is answered exactly once, and the answer
// (the certified command, the filter status, the smallest h per kind) exists only after the step:
// a valid command is answered from outcome(), a refused message at once from command().
// Each step blocks up to timeout_s for a valid command, so the loop runs in lock-step with the
// client (the simulation faster than real time when the client is). No valid command in time, or
// a stale one, gives Command::stop(reason): the loop decelerates within the FR3 limits and logs
// the reason. A refused message never reaches the robot and counts as no command (the step goes
// on waiting for a valid one until its timeout); the last valid command is never repeated.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "loop/control_loop.h"
#include "stream/protocol.h"
#include "stream/stream_settings.h"

namespace semsafe::stream {

// Counts for the episode summary.
struct StreamStats {
  int accepted = 0;          // commands used by a step (client stops included)
  int rejected = 0;          // refused messages other than stale ones (malformed, range, order, ...)
  int stale = 0;             // refused for their age (each stops its step)
  int timeouts = 0;          // times the client fell silent (a step without a command after commands or at start)
  int steps_without_command = 0;   // steps that stopped for lack of a command (timeouts and the idle steps after)
  int client_stops = 0;      // the client's own {"stop": ...}
  std::string last_stop_reason;
};
nlohmann::json to_json(const StreamStats& s);

// Binds and releases settings' endpoint, throwing what the StreamOperator constructor would: lets
// an episode refuse a busy or bad endpoint before it connects to a robot.
void check_endpoint(const StreamSettings& settings);

// Refuses (robot::ConfigError naming stream.timeout_s) a timeout with which waiting for a command
// would hold a real-time backend past its watchdog: with the franka backend the loop's clock is
// the arm's, so a step that waits timeout_s leaves the last command timeout_s + one control period
// old. (In simulation the clock stands still while the step waits.)
void check_timing(const StreamSettings& settings, bool real_arm, double control_period_s, double watchdog_s);

class StreamOperator final : public loop::Operator {
 public:
  using Clock = std::function<double()>;   // seconds, the receiver's side of the age check
  static double monotonic_s();             // CLOCK_MONOTONIC, what a client on this host stamps with

  // Binds the endpoint; throws robot::ConfigError("stream.endpoint '<e>': <zmq error>") when it
  // cannot. clock: for the age check (default monotonic_s); waiting always uses real time.
  explicit StreamOperator(const StreamSettings& settings, Clock clock = {});
  ~StreamOperator() override;
  StreamOperator(const StreamOperator&) = delete;
  StreamOperator& operator=(const StreamOperator&) = delete;

  // The endpoint clients connect to (a tcp wildcard port resolved).
  const std::string& endpoint() const { return endpoint_; }

  // Names of the groups whose h the step records carry: the reported filter's (StepRecord::
  // reported_h, preferred) and the acting filter's (FilterResult::group_h, used when a step has no
  // reported h). Without names the reply's h_min are all null.
  void set_group_names(std::vector<std::string> reported, std::vector<std::string> acting);

  loop::Command command(const loop::Observation& obs, double dt_s) override;
  void outcome(const loop::StepRecord& record) override;

  const StreamStats& stats() const { return stats_; }
  const StreamSettings& settings() const { return settings_; }

 private:
  struct Socket;
  loop::Command stop(std::string reason);
  void reply(const nlohmann::json& j);
  double wait_s() const;

  StreamSettings settings_;
  Clock clock_;
  std::unique_ptr<Socket> socket_;
  std::string endpoint_;
  std::vector<std::string> reported_names_, acting_names_;
  std::optional<std::uint64_t> last_seq_;
  std::optional<std::uint64_t> pending_seq_;   // accepted this step, answered in outcome()
  double pending_age_s_ = 0;
  int step_ = 0;
  bool got_first_ = false;
  bool idle_ = false;   // the client fell silent: short waits until it sends again
  StreamStats stats_;
};

}  // namespace semsafe::stream
