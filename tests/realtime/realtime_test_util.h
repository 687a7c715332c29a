// Helpers for the real-time layer tests: finite-difference limit checks on 1 ms command sequences
// and a kinematic joint model that integrates the command (what the FR3 does to dq_c, ideally).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/fr3_spec.h"
#include "robot/realtime/velocity_shaper.h"

namespace semsafe::robot::realtime::testing {

// Largest finite-difference acceleration and jerk (rad/s^2, rad/s^3) of a 1 ms sequence, per joint,
// counted from a start at rest (the samples before the first are zero velocity, zero acceleration).
struct Derivatives {
  Joints max_abs_velocity{};
  Joints max_abs_acceleration{};
  Joints max_abs_jerk{};
};

inline Derivatives finite_differences(const std::vector<Joints>& samples, const Joints& start_velocity = {}) {
  Derivatives d;
  Joints prev_v = start_velocity, prev_a{};
  for (const Joints& v : samples) {
    for (int j = 0; j < 7; ++j) {
      const double a = (v[j] - prev_v[j]) / kSamplePeriodS;
      const double jerk = (a - prev_a[j]) / kSamplePeriodS;
      d.max_abs_velocity[j] = std::max(d.max_abs_velocity[j], std::abs(v[j]));
      d.max_abs_acceleration[j] = std::max(d.max_abs_acceleration[j], std::abs(a));
      d.max_abs_jerk[j] = std::max(d.max_abs_jerk[j], std::abs(jerk));
      prev_a[j] = a;
    }
    prev_v = v;
  }
  return d;
}

// Relative slack for comparing finite differences (divided by 1e-6 s^2) with limits.
inline constexpr double kRoundoff = 1e-6;

inline Joints constant(double x) {
  Joints v;
  v.fill(x);
  return v;
}

}  // namespace semsafe::robot::realtime::testing
