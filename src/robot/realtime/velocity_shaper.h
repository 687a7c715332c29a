// Turns a joint-velocity reference into a 1 kHz command sequence that the FR3 accepts without a
// reflex: every 1 ms sample changes by at most the (margin-scaled) joint acceleration and jerk
// limits, and stays inside the velocity limits, including the position-dependent ones near a joint
// limit. Allocation-free; one instance per control loop.
#pragma once

#include "core/fr3_spec.h"
#include "robot/robot_backend.h"

namespace semsafe::robot::realtime {

// libfranka's control period: the robot checks each command against the previous one at 1 ms.
inline constexpr double kSamplePeriodS = 1e-3;

// Per-joint limits the shaper keeps to, already multiplied by the safety margin.
struct ShaperLimits {
  Joints velocity{};      // rad/s
  Joints acceleration{};  // rad/s^2
  Joints jerk{};          // rad/s^3
  // Position-dependent limit, tightened so that the shaper's own deceleration can follow it:
  // v <= sqrt(2 brake_accel (q_max - q - lookahead)) - offset (and the mirror image at q_min).
  Joints brake_accel{};   // rad/s^2, min(acceleration, margin^2 * fr3::kDdqDec)
  Joints offset{};        // rad/s, margin * fr3::kDqOffset
  double lookahead_s = 0; // covers the jerk ramp before full deceleration is reached

  // The FR3 limits (core/fr3_spec.h) times margin in (0, 1]; throws std::invalid_argument.
  static ShaperLimits fr3(double margin);
};

class VelocityShaper {
 public:
  explicit VelocityShaper(const ShaperLimits& limits);

  // One 1 ms sample: moves the command toward `reference` as fast as the limits allow without
  // overshoot, never leaving [lower_bound(q), upper_bound(q)]. `q` is the measured joint position
  // (rad). Non-finite entries of `reference` are treated as 0 (stop). Returns the new command.
  const Joints& step(const Joints& reference, const Joints& q);

  // Starts from a known commanded velocity with zero acceleration (e.g. the robot's dq_d).
  void reset(const Joints& velocity);

  // The velocity interval the shaper allows for joint j at position q with current velocity v.
  double upper_bound(int j, double q, double v) const;
  double lower_bound(int j, double q, double v) const;

  const Joints& velocity() const { return velocity_; }
  const Joints& acceleration() const { return acceleration_; }
  bool at_rest() const;  // velocity and acceleration exactly zero
  const ShaperLimits& limits() const { return limits_; }

 private:
  double next_acceleration(int j, double target) const;

  ShaperLimits limits_;
  Joints velocity_{};
  Joints acceleration_{};
};

// Largest a >= 0 such that one sample at a, followed by the fastest jerk-limited ramp of a back to
// zero (steps of delta = jerk * dt), changes the velocity by at most e >= 0. Exact for the
// discrete sequence the robot sees.
double max_acceleration_to_reach(double e, double delta, double dt);

}  // namespace semsafe::robot::realtime
