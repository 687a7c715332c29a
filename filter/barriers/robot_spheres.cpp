#include "filter/barriers/robot_spheres.h"

#include <algorithm>
#include <array>
#include <vector>

namespace semsafe::filter {
namespace {

// Housing rims (issue 19). The simulated arm collides with flat-ended cylinders that enclose the
// FR3 meshes (models/fr3.xml, facts §4.2); the cuRobo spheres (fitted to the Panda) leave the rims
// of their end faces uncovered by up to ~2 cm, and there the arm touched itself in the audited
// episodes while the filter's h_self was still 0.009-0.035 m: link5's joint-4-side housing end
// (y = 0.1299, r 0.0551) against link1 and link2, link1's top (z = 0.055, r 0.0555) against the
// hand, link1's joint-2 housing end (y = -0.1294, r 0.0552) against link5. One sphere per rim:
// centred on the axis 0.03 m inside the end face with radius sqrt(r^2 + 0.03^2) (+0.3 mm), it
// contains the end disc and the last 0.06 m of the mantle. link2's top end (z = 0.1295, r 0.0552)
// is where link5 touched it.
// The forearm (link5's z-cylinder, z in [-0.2646, 0.0522], r 0.0551) between the cuRobo spheres
// at z = 0 and -0.22: on-axis spheres 0.045 m apart with radius sqrt(0.0551^2 + 0.0225^2) (+0.5 mm)
// contain it (link1's joint-2 housing touched it there). link7's flange disc (z in [0.052, 0.1068],
// r 0.0905), which touched objects and link1: a ring of 8 spheres of radius 0.048 at radius 0.065,
// z 0.0794 (the disc's centre is in the cuRobo sphere at z 0.07 and faces the hand); the worst-covered point
// of the rim (between two ring spheres, on a face) is
// sqrt((0.0905 - 0.065 cos 22.5deg)^2 + (0.065 sin 22.5deg)^2 + 0.0274^2) = 0.0479 m from the nearest centre.
// The hand's two capsules (models/fr3.xml: y in [-0.05, 0.05] at z 0.04, r 0.04, and at z 0.10,
// r 0.02; the cuRobo hand spheres are only 0.022 m thick in x, and the hand touched link1 and link2
// there): spheres on each segment, spaced s = 0.025 and 0.02 m, radius sqrt(r^2 + (s/2)^2).
constexpr std::array<fr3::CollisionSphere, 27> kHousingRimSpheres = {{
    {fr3::kHand, 0.0, -0.0500, 0.04, 0.0420},
    {fr3::kHand, 0.0, -0.0250, 0.04, 0.0420},
    {fr3::kHand, 0.0, 0.0000, 0.04, 0.0420},
    {fr3::kHand, 0.0, 0.0250, 0.04, 0.0420},
    {fr3::kHand, 0.0, 0.0500, 0.04, 0.0420},
    {fr3::kHand, 0.0, -0.0500, 0.10, 0.0225},
    {fr3::kHand, 0.0, -0.0300, 0.10, 0.0225},
    {fr3::kHand, 0.0, -0.0100, 0.10, 0.0225},
    {fr3::kHand, 0.0, 0.0100, 0.10, 0.0225},
    {fr3::kHand, 0.0, 0.0300, 0.10, 0.0225},
    {fr3::kHand, 0.0, 0.0500, 0.10, 0.0225},
    {fr3::kLink1, 0.0, 0.0, 0.025, 0.0634},      // z-cylinder top, z <= 0.055, r 0.0555
    {fr3::kLink1, 0.0, -0.0994, 0.0, 0.0630},    // joint-2 housing end, y >= -0.1294, r 0.0552
    {fr3::kLink2, 0.0, 0.0, 0.0995, 0.0630},     // z-cylinder top, z <= 0.1295, r 0.0552
    {fr3::kLink5, 0.0, 0.0999, 0.0, 0.0630},     // joint-4-side housing end, y <= 0.1299, r 0.0551
    {fr3::kLink5, 0.0, 0.0, -0.060, 0.0600},
    {fr3::kLink5, 0.0, 0.0, -0.105, 0.0600},
    {fr3::kLink5, 0.0, 0.0, -0.150, 0.0600},
    {fr3::kLink5, 0.0, 0.0, -0.195, 0.0600},
    {fr3::kLink7, 0.0650, 0.0000, 0.0794, 0.0480},
    {fr3::kLink7, 0.0460, 0.0460, 0.0794, 0.0480},
    {fr3::kLink7, 0.0000, 0.0650, 0.0794, 0.0480},
    {fr3::kLink7, -0.0460, 0.0460, 0.0794, 0.0480},
    {fr3::kLink7, -0.0650, 0.0000, 0.0794, 0.0480},
    {fr3::kLink7, -0.0460, -0.0460, 0.0794, 0.0480},
    {fr3::kLink7, -0.0000, -0.0650, 0.0794, 0.0480},
    {fr3::kLink7, 0.0460, -0.0460, 0.0794, 0.0480},
}};

// link0's base block (models/fr3.xml: box centre (-0.0413, 0, 0.07), half-size 0.113 x 0.0946 x
// 0.07), which link5 and link6 touched at its top and side corners: a 2 x 2 layer of spheres at
// the centres of its quarters, radius sqrt(0.0565^2 + 0.0473^2 + 0.07^2) (+0.4 mm), contains it.
// Only for the filter (RobotSpheres::kWithBaseCover): the base never moves and stands at the
// table's edge, so these spheres reach into the table; the ground-truth checker keeps the
// cuRobo base.
constexpr std::array<fr3::CollisionSphere, 4> kBaseCoverSpheres = {{
    {fr3::kLink0, -0.0978, 0.0473, 0.07, 0.1020},
    {fr3::kLink0, -0.0978, -0.0473, 0.07, 0.1020},
    {fr3::kLink0, 0.0153, 0.0473, 0.07, 0.1020},
    {fr3::kLink0, 0.0153, -0.0473, 0.07, 0.1020},
}};

}  // namespace

RobotSpheres::RobotSpheres(const HeldObject& held, BaseCover base) {
  std::array<int, fr3::kNumBodies> per_body{};
  std::vector<fr3::CollisionSphere> robot(fr3::kCollisionSpheres.begin(), fr3::kCollisionSpheres.end());
  robot.insert(robot.end(), kHousingRimSpheres.begin(), kHousingRimSpheres.end());
  if (base == kWithBaseCover) robot.insert(robot.end(), kBaseCoverSpheres.begin(), kBaseCoverSpheres.end());
  for (const fr3::CollisionSphere& s : robot) {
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
