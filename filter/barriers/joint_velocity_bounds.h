// Joint velocity box of the filter's QP: the FR3's position-dependent limits
// (fr3::lower/upper_velocity_limit, which brake towards the position limits) scaled by a factor
// in (0, 1]. Always contains u = 0, so it never makes the QP infeasible on its own.
#pragma once

#include "filter/kinematics/fr3_kinematics.h"

namespace semsafe::filter {

struct VelocityBox { Vector7d lower, upper; };   // rad/s

// scale in (0, 1] multiplies both sides.
VelocityBox joint_velocity_bounds(const Vector7d& q, double scale);

}  // namespace semsafe::filter
