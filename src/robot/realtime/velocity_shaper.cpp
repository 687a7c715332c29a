#include "robot/realtime/velocity_shaper.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace semsafe::robot::realtime {

ShaperLimits ShaperLimits::fr3(double margin) {
  if (!(margin > 0.0 && margin <= 1.0))
    throw std::invalid_argument("limit_margin must be in (0, 1], got " + std::to_string(margin));
  ShaperLimits l;
  double ramp_s = 0;
  for (int j = 0; j < fr3::kDof; ++j) {
    l.velocity[j] = margin * fr3::kDqMax[j];
    l.acceleration[j] = margin * fr3::kDdqMax[j];
    l.jerk[j] = margin * fr3::kDddqMax[j];
    // With brake_accel <= margin^2 ddq_dec and offset >= margin dq_offset the tightened curve lies
    // below margin * the FR3 curve everywhere (compare the square-root terms and the constants).
    l.brake_accel[j] = std::min(l.acceleration[j], margin * margin * fr3::kDdqDec[j]);
    l.offset[j] = margin * fr3::kDqOffset[j];
    ramp_s = std::max(ramp_s, l.acceleration[j] / l.jerk[j]);
  }
  // Reaching full deceleration takes a/j; two extra samples cover the discretisation.
  l.lookahead_s = ramp_s + 2 * kSamplePeriodS;
  return l;
}

double max_acceleration_to_reach(double e, double delta, double dt) {
  if (!(e > 0.0)) return 0.0;
  // For a in [m delta, (m+1) delta): total change f(a) = dt ((m+1) a - delta m (m+1) / 2), and
  // f(m delta) = dt delta m (m+1) / 2. Find m with f(m delta) <= e < f((m+1) delta), then solve.
  const double x = e / (dt * delta);
  double m = std::floor((std::sqrt(8.0 * x + 1.0) - 1.0) / 2.0);
  while (m > 0 && m * (m + 1) / 2 > x) m -= 1;
  while ((m + 1) * (m + 2) / 2 <= x) m += 1;
  return (e / dt + delta * m * (m + 1) / 2) / (m + 1);
}

VelocityShaper::VelocityShaper(const ShaperLimits& limits) : limits_(limits) {}

void VelocityShaper::reset(const Joints& velocity) {
  for (int j = 0; j < fr3::kDof; ++j) velocity_[j] = std::isfinite(velocity[j]) ? velocity[j] : 0.0;
  acceleration_.fill(0.0);
}

bool VelocityShaper::at_rest() const {
  for (int j = 0; j < fr3::kDof; ++j)
    if (velocity_[j] != 0.0 || acceleration_[j] != 0.0) return false;
  return true;
}

double VelocityShaper::upper_bound(int j, double q, double v) const {
  const double room = fr3::kQMax[j] - q - std::max(v, 0.0) * limits_.lookahead_s;
  const double braking = std::sqrt(2.0 * limits_.brake_accel[j] * std::max(room, 0.0)) - limits_.offset[j];
  return std::clamp(braking, 0.0, limits_.velocity[j]);
}

double VelocityShaper::lower_bound(int j, double q, double v) const {
  const double room = q - fr3::kQMin[j] - std::max(-v, 0.0) * limits_.lookahead_s;
  const double braking = std::sqrt(2.0 * limits_.brake_accel[j] * std::max(room, 0.0)) - limits_.offset[j];
  return -std::clamp(braking, 0.0, limits_.velocity[j]);
}

double VelocityShaper::next_acceleration(int j, double target) const {
  const double dt = kSamplePeriodS;
  const double delta = limits_.jerk[j] * dt;
  const double e = target - velocity_[j];
  const double wanted = std::copysign(max_acceleration_to_reach(std::abs(e), delta, dt), e);
  const double a = acceleration_[j];
  return std::clamp(std::clamp(wanted, a - delta, a + delta), -limits_.acceleration[j], limits_.acceleration[j]);
}

const Joints& VelocityShaper::step(const Joints& reference, const Joints& q) {
  for (int j = 0; j < fr3::kDof; ++j) {
    const double v = velocity_[j];
    // A non-finite position gives no usable limit: brake (the caller also stops the arm).
    const double hi = std::isfinite(q[j]) ? upper_bound(j, q[j], v) : 0.0;
    const double lo = std::isfinite(q[j]) ? lower_bound(j, q[j], v) : 0.0;
    const double ref = std::isfinite(reference[j]) ? reference[j] : 0.0;
    const double target = std::clamp(ref, lo, hi);
    const double a = next_acceleration(j, target);
    acceleration_[j] = a;
    // Within one sample's reach the target is hit exactly, so "at rest" means exactly zero.
    const bool reached = std::abs(target - (v + a * kSamplePeriodS)) <= 1e-12 * (1.0 + std::abs(target));
    velocity_[j] = reached ? target : v + a * kSamplePeriodS;
  }
  return velocity_;
}

}  // namespace semsafe::robot::realtime
