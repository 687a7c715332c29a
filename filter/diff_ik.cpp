#include "filter/diff_ik.h"

#include <Eigen/Cholesky>

#include <stdexcept>

namespace semsafe::filter {

DiffIk::DiffIk(DiffIkSettings settings, const Eigen::Isometry3d& base) : settings_(settings), kin_(base) {
  if (!(settings_.damping > 0.0) || !(settings_.posture_gain >= 0.0) || !(settings_.max_joint_speed > 0.0) ||
      !settings_.posture.allFinite()) {
    throw std::invalid_argument("DiffIk: damping and max_joint_speed must be > 0, posture_gain >= 0, posture finite");
  }
}

Vector7d DiffIk::solve(const Vector7d& q, const Vector6d& twist) {
  if (!q.allFinite() || !twist.allFinite()) return Vector7d::Zero();
  kin_.update(q);
  Jacobian6 J;
  kin_.tcp_jacobian(J);
  const Eigen::Matrix<double, 6, 6> JJt =
      J * J.transpose() + settings_.damping * settings_.damping * Eigen::Matrix<double, 6, 6>::Identity();
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(JJt);
  const Eigen::Matrix<double, 7, 6> J_pinv = J.transpose() * ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  const Vector7d posture = settings_.posture_gain * (settings_.posture - q);
  Vector7d u = J_pinv * twist + (Eigen::Matrix<double, 7, 7>::Identity() - J_pinv * J) * posture;
  const double peak = u.cwiseAbs().maxCoeff();
  if (peak > settings_.max_joint_speed) u *= settings_.max_joint_speed / peak;
  return u.allFinite() ? u : Vector7d::Zero();
}

}  // namespace semsafe::filter
