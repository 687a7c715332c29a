#include "filter/barriers/robot_spheres.h"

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
}

void RobotSpheres::update(const Fr3Kinematics& kin) {
  for (std::size_t i = 0; i < local_.size(); ++i) {
    center_[i] = kin.point(frame_[i], local_[i]);
    kin.point_jacobian(frame_[i], center_[i], jacobian_[i]);
  }
}

void RobotSpheres::update_centers(const Fr3Kinematics& kin) {
  for (std::size_t i = 0; i < local_.size(); ++i) center_[i] = kin.point(frame_[i], local_[i]);
}

}  // namespace semsafe::filter
