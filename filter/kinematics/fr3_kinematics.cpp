#include "filter/kinematics/fr3_kinematics.h"

#include <cmath>

namespace semsafe::filter {

Fr3Kinematics::Fr3Kinematics(const Eigen::Isometry3d& base) : base_(base) { update(Vector7d::Zero()); }

void Fr3Kinematics::set_base(const Eigen::Isometry3d& base) {
  base_ = base;
  update(q_);
}

void Fr3Kinematics::update(const Vector7d& q) {
  q_ = q;
  rot_[kFrameLink0] = base_.linear();
  pos_[kFrameLink0] = base_.translation();
  for (int i = 0; i < fr3::kDof; ++i) {
    // Modified DH: T = RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
    const fr3::DhRow& dh = fr3::kDh[i];
    const double ca = std::cos(dh.alpha), sa = std::sin(dh.alpha);
    const double ct = std::cos(q[i]), st = std::sin(q[i]);
    Eigen::Matrix3d R_local;
    R_local << ct, -st, 0.0,
               ca * st, ca * ct, -sa,
               sa * st, sa * ct, ca;
    const Eigen::Vector3d p_local(dh.a, -sa * dh.d, ca * dh.d);
    pos_[i + 1] = pos_[i] + rot_[i] * p_local;
    rot_[i + 1] = rot_[i] * R_local;
  }
  rot_[kFrameFlange] = rot_[fr3::kLink7];
  pos_[kFrameFlange] = pos_[fr3::kLink7] + rot_[fr3::kLink7].col(2) * fr3::kFlangeD;
  rot_[kFrameHand] = rot_[kFrameFlange] * Eigen::AngleAxisd(fr3::kHandYaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pos_[kFrameHand] = pos_[kFrameFlange];
  rot_[kFrameTcp] = rot_[kFrameHand];
  pos_[kFrameTcp] = pos_[kFrameHand] + rot_[kFrameHand].col(2) * fr3::kTcpOffset;
}

int Fr3Kinematics::moving_joints(int frame) { return frame <= fr3::kLink7 ? frame : fr3::kDof; }

void Fr3Kinematics::point_jacobian(int frame, const Eigen::Vector3d& p_world, Jacobian3& J) const {
  const int n = moving_joints(frame);
  for (int j = 0; j < fr3::kDof; ++j) {
    // Joint j+1 rotates about the z axis of frame link(j+1).
    if (j < n) J.col(j) = rot_[j + 1].col(2).cross(p_world - pos_[j + 1]);
    else J.col(j).setZero();
  }
}

void Fr3Kinematics::angular_jacobian(int frame, Jacobian3& J) const {
  const int n = moving_joints(frame);
  for (int j = 0; j < fr3::kDof; ++j) {
    if (j < n) J.col(j) = rot_[j + 1].col(2);
    else J.col(j).setZero();
  }
}

void Fr3Kinematics::tcp_jacobian(Jacobian6& J) const {
  Jacobian3 Jv, Jw;
  point_jacobian(kFrameTcp, pos_[kFrameTcp], Jv);
  angular_jacobian(kFrameTcp, Jw);
  J.topRows<3>() = Jv;
  J.bottomRows<3>() = Jw;
}

}  // namespace semsafe::filter
