#include "filter/barriers/joint_velocity_bounds.h"

#include <algorithm>

namespace semsafe::filter {

VelocityBox joint_velocity_bounds(const Vector7d& q, double scale) {
  VelocityBox box;
  for (int j = 0; j < fr3::kDof; ++j) {
    box.lower[j] = std::min(0.0, scale * fr3::lower_velocity_limit(j, q[j]));
    box.upper[j] = std::max(0.0, scale * fr3::upper_velocity_limit(j, q[j]));
  }
  return box;
}

}  // namespace semsafe::filter
