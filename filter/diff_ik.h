// Differential IK: a Cartesian TCP twist (v, omega in the world frame) to the uncertified joint
// velocity u_cmd the safety filter receives (the paper's Fig. 2), by damped least squares with a
// null-space posture term that pulls towards the `ready` configuration. Allocation-free.
#pragma once

#include "filter/kinematics/fr3_kinematics.h"

namespace semsafe::filter {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct DiffIkSettings {
  double damping = 0.05;          // lambda of (J J' + lambda^2 I)^-1, m (keeps u bounded at singularities)
  double posture_gain = 1.0;      // 1/s: null-space velocity k (q_posture - q)
  Vector7d posture = Eigen::Map<const Vector7d>(fr3::kReady.data());
  double max_joint_speed = 2.0;   // rad/s: u is scaled down uniformly beyond this (infinity norm)
};

class DiffIk {
 public:
  explicit DiffIk(DiffIkSettings settings = {}, const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity());
  // u = J#(q) twist + (I - J# J) k (q_posture - q), J# = J'(J J' + lambda^2 I)^-1.
  // A non-finite q or twist gives u = 0.
  Vector7d solve(const Vector7d& q, const Vector6d& twist);
  const DiffIkSettings& settings() const { return settings_; }

 private:
  DiffIkSettings settings_;
  Fr3Kinematics kin_;
};

}  // namespace semsafe::filter
