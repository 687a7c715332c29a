// Analytic forward kinematics and Jacobians of the FR3 (modified DH of core/fr3_spec.h), for the
// safety filter's barriers and differential IK. Fixed-size Eigen only: update() and every query
// allocate nothing, so the filter step can run under EIGEN_RUNTIME_NO_MALLOC.
#pragma once

#include <Eigen/Geometry>

#include <array>

#include "core/fr3_spec.h"

namespace semsafe::filter {

using Vector7d = Eigen::Matrix<double, 7, 1>;
using Jacobian3 = Eigen::Matrix<double, 3, 7>;   // 3 x 7: d(point or rotation)/dq
using Jacobian6 = Eigen::Matrix<double, 6, 7>;   // [translational; angular]

// Frame indices: 0..8 are fr3::Body (link0..link7, hand), then the flange (link8) and the TCP.
enum KinFrame : int {
  kFrameLink0 = fr3::kLink0, kFrameHand = fr3::kHand, kFrameFlange = fr3::kNumBodies, kFrameTcp, kNumFrames
};

class Fr3Kinematics {
 public:
  // base: pose of link0 in the world (default: the robot base at the world origin).
  explicit Fr3Kinematics(const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity());

  void set_base(const Eigen::Isometry3d& base);
  const Eigen::Isometry3d& base() const { return base_; }

  // Recomputes every frame for the joint angles q (rad).
  void update(const Vector7d& q);
  const Vector7d& q() const { return q_; }

  // World rotation and origin of a frame (KinFrame index).
  const Eigen::Matrix3d& rotation(int frame) const { return rot_[frame]; }
  const Eigen::Vector3d& origin(int frame) const { return pos_[frame]; }
  Eigen::Vector3d point(int frame, const Eigen::Vector3d& p_local) const { return rot_[frame] * p_local + pos_[frame]; }

  // Translational Jacobian of a point fixed on a frame's body, given by its current world
  // position: column j is z_j x (p - o_j) for the joints that move the body, zero otherwise.
  void point_jacobian(int frame, const Eigen::Vector3d& p_world, Jacobian3& J) const;
  // Angular (world-frame) Jacobian of a frame's body: column j is z_j for the joints that move it.
  void angular_jacobian(int frame, Jacobian3& J) const;
  // TCP twist Jacobian [v; omega] in the world frame, for differential IK.
  void tcp_jacobian(Jacobian6& J) const;

  // Number of joints that move a frame's body (link k: k; hand, flange, TCP: 7).
  static int moving_joints(int frame);

 private:
  Eigen::Isometry3d base_;
  Vector7d q_ = Vector7d::Zero();
  std::array<Eigen::Matrix3d, kNumFrames> rot_;
  std::array<Eigen::Vector3d, kNumFrames> pos_;
};

}  // namespace semsafe::filter
