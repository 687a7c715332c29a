// The one way a command is brought to rest: each joint's velocity moved towards zero by at most
// its deceleration limit times the period, never past zero. The filter's safe stop, the tracking
// monitor's stop and the control loop's operator stop all decelerate through it (fr3::kDdqMax by
// default). Allocation-free.
#pragma once

#include <Eigen/Core>

#include <algorithm>

#include "core/fr3_spec.h"

namespace semsafe::filter {

inline Eigen::Matrix<double, 7, 1> decelerated(const Eigen::Matrix<double, 7, 1>& u_rad_s, double dt_s,
                                               const fr3::JointArray& ddq_max_rad_s2 = fr3::kDdqMax) {
  Eigen::Matrix<double, 7, 1> out;
  for (int j = 0; j < 7; ++j) {
    const double dv = ddq_max_rad_s2[j] * dt_s;
    out[j] = u_rad_s[j] > 0 ? std::max(0.0, u_rad_s[j] - dv) : std::min(0.0, u_rad_s[j] + dv);
  }
  return out;
}

}  // namespace semsafe::filter
