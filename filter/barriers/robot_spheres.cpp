#include "filter/barriers/robot_spheres.h"

#include <algorithm>
#include <array>

namespace semsafe::filter {

RobotSpheres::RobotSpheres(const HeldObject& held) {
  std::array<int, fr3::kNumBodies> per_body{};
  for (const fr3::CollisionSphere& s : fr3::kCollisionSpheres) {
    body_.push_back(s.body);
    frame_.push_back(s.body);
    local_.emplace_back(s.x, s.y, s.z);
    radius_.push_back(s.radius);
    label_.push_back(std::string(fr3::body_name(s.body)) + "s" + std::to_string(per_body[s.body]++));
  }
  num_robot_ = size();
  for (std::size_t k = 0; k < held.spheres.size(); ++k) {
    body_.push_back(kHeldBody);
    frame_.push_back(kFrameTcp);
    local_.push_back(held.spheres[k].center_tcp);
    radius_.push_back(held.spheres[k].radius);
    label_.push_back("held" + std::to_string(k));
  }
  center_.assign(local_.size(), Eigen::Vector3d::Zero());
  jacobian_.assign(local_.size(), Jacobian3::Zero());
  jacobian_valid_.assign(local_.size(), 0);
  for (int i = 0; i < size(); ++i) {
    auto it = std::find_if(bodies_.begin(), bodies_.end(), [&](const BodyBall& b) { return b.body == body_[i]; });
    if (it == bodies_.end()) it = bodies_.insert(bodies_.end(), BodyBall{body_[i], frame_[i], Eigen::Vector3d::Zero(), 0.0, {}});
    it->spheres.push_back(i);
  }
  for (BodyBall& b : bodies_) {
    for (int i : b.spheres) b.center_local += local_[i];
    b.center_local /= static_cast<double>(b.spheres.size());
    for (int i : b.spheres) b.radius = std::max(b.radius, (local_[i] - b.center_local).norm() + radius_[i]);
  }
  body_center_.assign(bodies_.size(), Eigen::Vector3d::Zero());
}

void RobotSpheres::update(const Fr3Kinematics& kin) {
  kin_ = &kin;
  for (std::size_t i = 0; i < local_.size(); ++i) {
    center_[i] = kin.point(frame_[i], local_[i]);
    jacobian_valid_[i] = 0;
  }
  for (std::size_t k = 0; k < bodies_.size(); ++k) body_center_[k] = kin.point(bodies_[k].frame, bodies_[k].center_local);
}

const Jacobian3& RobotSpheres::jacobian(int i) const {
  if (!jacobian_valid_[i]) {
    kin_->point_jacobian(frame_[i], center_[i], jacobian_[i]);
    jacobian_valid_[i] = 1;
  }
  return jacobian_[i];
}

}  // namespace semsafe::filter
