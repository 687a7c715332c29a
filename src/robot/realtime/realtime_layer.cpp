#include "robot/realtime/realtime_layer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace semsafe::robot::realtime {
namespace {

bool all_finite(const Joints& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

void copy_message(char (&out)[kMessageChars], const char* message) {
  if (!message) {
    out[0] = '\0';
    return;
  }
  std::strncpy(out, message, kMessageChars - 1);
  out[kMessageChars - 1] = '\0';
}

}  // namespace

const char* stop_cause_name(StopCause cause) {
  switch (cause) {
    case StopCause::kNone: return "none";
    case StopCause::kStaleCommand: return "stale certified command (watchdog)";
    case StopCause::kNonFiniteCommand: return "non-finite certified command";
    case StopCause::kFilterException: return "filter exception";
    case StopCause::kInvalidState: return "non-finite measured joint state";
    case StopCause::kRequested: return "stop requested";
  }
  return "unknown";
}

RealtimeLayer::RealtimeLayer(const RealtimeConfig& config)
    : config_(config), ramp_s_(0), shaper_(ShaperLimits::fr3(0.9)) {
  validate_realtime_config(config, "robot realtime");
  // Whole samples, rounded down, so that a ramp ends before the next command can arrive (45 Hz
  // commands come 22 or 23 samples apart); otherwise each ramp would restart short of its target.
  ramp_s_ = std::max(1.0, std::floor(1.0 / (config.filter_rate_hz * kSamplePeriodS) + 1e-9)) * kSamplePeriodS;
  shaper_ = VelocityShaper(ShaperLimits::fr3(config.limit_margin));
}

void RealtimeLayer::publish(const Joints& dq, double stamp_s) {
  CertifiedCommand c;
  c.dq = dq;
  c.stamp_s = stamp_s;
  c.seq = next_seq_++;
  for (int j = 0; j < fr3::kDof; ++j) {
    if (!std::isfinite(dq[j])) {
      c.fault = StopCause::kNonFiniteCommand;
      std::snprintf(c.message, kMessageChars, "certified joint velocity of joint %d is not finite", j + 1);
      c.dq.fill(0.0);
      break;
    }
  }
  if (!std::isfinite(stamp_s) && c.fault == StopCause::kNone) {
    c.fault = StopCause::kNonFiniteCommand;
    std::snprintf(c.message, kMessageChars, "certified command has a non-finite time stamp");
  }
  command_.write(c);
}

void RealtimeLayer::publish_fault(StopCause cause, double stamp_s, const char* message) {
  CertifiedCommand c;
  c.stamp_s = stamp_s;
  c.seq = next_seq_++;
  c.fault = cause == StopCause::kNone ? StopCause::kFilterException : cause;
  copy_message(c.message, message);
  command_.write(c);
}

void RealtimeLayer::reset_command(const Joints& dq) { shaper_.reset(dq); }

void RealtimeLayer::log_event(LogKind kind, StopCause cause, double now, double age, const char* message) noexcept {
  LogEvent e;
  e.kind = kind;
  e.cause = cause;
  e.time_s = now;
  e.command_age_s = age;
  e.velocity = shaper_.velocity();
  copy_message(e.message, message);
  log_.try_push(e);  // a full ring drops the event and counts it (LogRing::dropped)
}

void RealtimeLayer::trip(StopCause cause, double now, double age, const char* message) noexcept {
  stop_cause_.store(cause, std::memory_order_release);
  log_event(LogKind::kStop, cause, now, age, message);
}

void RealtimeLayer::take_new_command(double now) {
  const CertifiedCommand& c = command_.read();
  if (c.seq == last_seq_ || c.seq <= rearm_seq_) return;
  last_seq_ = c.seq;
  const double age = have_command_ ? now - command_stamp_ : -1.0;
  if (c.fault != StopCause::kNone) return trip(c.fault, now, age, c.message);
  if (!all_finite(c.dq)) return trip(StopCause::kNonFiniteCommand, now, age, "non-finite certified command");
  if (!have_command_) log_event(LogKind::kFirstCommand, StopCause::kNone, now, 0.0, nullptr);
  // A stamp from the future would postpone the watchdog: count the age from now instead.
  command_stamp_ = std::min(c.stamp_s, now);
  ramp_from_ = reference_;
  for (int j = 0; j < fr3::kDof; ++j) ramp_to_[j] = config_.velocity_scale * c.dq[j];
  ramp_start_ = now;
  have_command_ = true;
}

void RealtimeLayer::update_reference(double now) {
  if (!have_command_) {
    reference_.fill(0.0);
    return;
  }
  if (config_.interpolation == Interpolation::kHold) {
    reference_ = ramp_to_;
    return;
  }
  // The sample at which the command arrives already takes the first step of the ramp.
  const double s = std::clamp((now - ramp_start_ + kSamplePeriodS) / ramp_s_, 0.0, 1.0);
  for (int j = 0; j < fr3::kDof; ++j) reference_[j] = ramp_from_[j] + s * (ramp_to_[j] - ramp_from_[j]);
}

const Joints& RealtimeLayer::tick(const Joints& q, const Joints& dq, double elapsed_s) noexcept {
  now_ += (std::isfinite(elapsed_s) && elapsed_s >= 0) ? elapsed_s : kSamplePeriodS;
  clock_s_.store(now_, std::memory_order_release);
  const bool state_ok = all_finite(q) && all_finite(dq);
  if (state_ok) last_finite_q_ = q;
  JointState s;
  s.q = last_finite_q_;
  if (state_ok) s.dq = dq;
  s.time_s = now_;
  state_.write(s);
  has_state_.store(true, std::memory_order_release);

  if (!stopped()) {
    rearm_requested_.store(false, std::memory_order_relaxed);  // a rearm only leaves a stop
    if (stop_requested_.load(std::memory_order_acquire)) {
      trip(StopCause::kRequested, now_, have_command_ ? now_ - command_stamp_ : -1.0, nullptr);
    } else if (!state_ok) {
      trip(StopCause::kInvalidState, now_, have_command_ ? now_ - command_stamp_ : -1.0, nullptr);
    } else {
      take_new_command(now_);
      if (!stopped() && have_command_ && now_ - command_stamp_ > config_.watchdog_s)
        trip(StopCause::kStaleCommand, now_, now_ - command_stamp_, nullptr);
    }
  } else if (shaper_.at_rest() && rearm_requested_.exchange(false, std::memory_order_acq_rel)) {
    // Commands published before the rearm are stale by definition: wait for a fresh one.
    rearm_seq_ = command_.read().seq;
    last_seq_ = rearm_seq_;
    have_command_ = false;
    reference_.fill(0.0);
    stop_requested_.store(false, std::memory_order_release);
    at_rest_after_stop_.store(false, std::memory_order_release);
    stop_cause_.store(StopCause::kNone, std::memory_order_release);
    log_event(LogKind::kRearmed, StopCause::kNone, now_, -1.0, nullptr);
  }

  if (stopped()) reference_.fill(0.0);
  else update_reference(now_);

  const Joints& out = shaper_.step(reference_, last_finite_q_);
  if (stopped() && shaper_.at_rest()) at_rest_after_stop_.store(true, std::memory_order_release);
  return out;
}

}  // namespace semsafe::robot::realtime
