// The 1 kHz layer between a safety filter running at its own rate and the FR3's joint-velocity
// interface: takes the latest certified joint velocity through a lock-free handoff, interpolates
// between filter updates, shapes the result to the FR3 limits, and stops the arm (jerk-limited)
// when the command goes stale, the filter fails or anything is non-finite. The tick() path does
// no allocation, locking or I/O; its events leave through a lock-free ring to a writer thread.
#pragma once

#include <atomic>
#include <cstdint>

#include "robot/realtime/realtime_config.h"
#include "robot/realtime/spsc_ring.h"
#include "robot/realtime/triple_buffer.h"
#include "robot/realtime/velocity_shaper.h"
#include "robot/robot_backend.h"

namespace semsafe::robot::realtime {

enum class StopCause : std::uint8_t {
  kNone = 0,
  kStaleCommand,    // watchdog: the newest certified command is older than watchdog_s
  kNonFiniteCommand,
  kFilterException, // the producer threw
  kInvalidState,    // non-finite measured joint state
  kRequested,       // request_stop() (shutdown, operator)
};
const char* stop_cause_name(StopCause cause);

inline constexpr int kMessageChars = 120;  // fixed so that messages cross threads without allocation

// What the filter side hands to the 1 kHz loop.
struct CertifiedCommand {
  Joints dq{};                  // rad/s
  double stamp_s = 0;           // layer clock time of the state the command was computed from
  std::uint64_t seq = 0;        // 0 = nothing published yet
  StopCause fault = StopCause::kNone;  // not kNone: the producer failed, stop
  char message[kMessageChars] = {};
};

enum class LogKind : std::uint8_t { kStop, kRearmed, kFirstCommand, kDropped };

struct LogEvent {
  LogKind kind = LogKind::kStop;
  StopCause cause = StopCause::kNone;
  double time_s = 0;        // layer clock
  double command_age_s = 0; // age of the newest certified command at the event (-1: none yet)
  Joints velocity{};        // commanded joint velocity at the event, rad/s
  char message[kMessageChars] = {};
};

using LogRing = SpscRing<LogEvent, 256>;

class RealtimeLayer {
 public:
  // Throws ConfigError for a bad configuration.
  explicit RealtimeLayer(const RealtimeConfig& config);
  RealtimeLayer(const RealtimeLayer&) = delete;
  RealtimeLayer& operator=(const RealtimeLayer&) = delete;

  // --- Filter side: exactly one thread calls these. ---
  // A certified command computed from the state stamped stamp_s (JointState::time_s of
  // latest_state()). Non-finite entries are published as a kNonFiniteCommand fault.
  void publish(const Joints& dq, double stamp_s);
  // The producer failed: the arm stops with this cause; `message` is copied (truncated).
  void publish_fault(StopCause cause, double stamp_s, const char* message);
  // The newest measured state, time_s on the layer clock. One reader thread.
  JointState latest_state() { return state_.read(); }
  // False until the first tick() has published a measured state.
  bool has_state() const { return has_state_.load(std::memory_order_acquire); }

  // --- Any thread. ---
  void request_stop() { stop_requested_.store(true, std::memory_order_release); }
  // Leave a latched stop once the arm is at rest; a certified command newer than the rearm is
  // needed before it moves again.
  void rearm() { rearm_requested_.store(true, std::memory_order_release); }
  bool stopped() const { return stop_cause_.load(std::memory_order_acquire) != StopCause::kNone; }
  StopCause stop_cause() const { return stop_cause_.load(std::memory_order_acquire); }
  // True once stopped and the command is exactly zero velocity and acceleration.
  bool stopped_at_rest() const { return at_rest_after_stop_.load(std::memory_order_acquire); }
  double now_s() const { return clock_s_.load(std::memory_order_acquire); }

  // --- The 1 kHz loop: one thread. ---
  // Measured q (rad) and dq (rad/s); elapsed_s since the previous tick (libfranka's period; 0 on
  // the first call). Returns the joint-velocity command for this 1 ms sample: always finite.
  const Joints& tick(const Joints& q, const Joints& dq, double elapsed_s) noexcept;
  // Starts the shaper from the robot's current commanded velocity (libfranka: dq_d, normally 0).
  void reset_command(const Joints& dq);

  // --- The log writer thread pops; the 1 kHz loop pushes. ---
  LogRing& log() { return log_; }

  const RealtimeConfig& config() const { return config_; }
  const VelocityShaper& shaper() const { return shaper_; }
  // Reference before shaping at the last tick (interpolated, scaled), rad/s.
  const Joints& reference() const { return reference_; }

 private:
  void take_new_command(double now);
  void update_reference(double now);
  void trip(StopCause cause, double now, double age, const char* message) noexcept;
  void log_event(LogKind kind, StopCause cause, double now, double age, const char* message) noexcept;

  RealtimeConfig config_;
  double ramp_s_;  // ramp duration: the filter period in whole samples, rounded down

  TripleBuffer<CertifiedCommand> command_;
  TripleBuffer<JointState> state_;
  LogRing log_;

  // Filter side only.
  std::uint64_t next_seq_ = 1;

  // 1 kHz side only.
  VelocityShaper shaper_;
  double now_ = 0;
  std::uint64_t last_seq_ = 0;
  std::uint64_t rearm_seq_ = 0;    // commands at or below this are from before the last stop
  bool have_command_ = false;
  double command_stamp_ = 0;
  Joints ramp_from_{}, ramp_to_{}, reference_{};
  double ramp_start_ = 0;
  Joints last_finite_q_{};

  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> rearm_requested_{false};
  std::atomic<StopCause> stop_cause_{StopCause::kNone};
  std::atomic<bool> at_rest_after_stop_{false};
  std::atomic<double> clock_s_{0.0};
  std::atomic<bool> has_state_{false};
};

}  // namespace semsafe::robot::realtime
