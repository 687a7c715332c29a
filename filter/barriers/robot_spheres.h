// World centres and translational Jacobians of the robot's collision spheres (fr3::kCollisionSpheres)
// plus optional spheres of a held object fixed in the TCP frame, refreshed once per filter step and
// shared by the environment- and self-collision barriers. Allocation-free after construction.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "filter/kinematics/fr3_kinematics.h"

namespace semsafe::filter {

// A sphere of the held object, centre in the TCP frame (m).
struct HeldSphere { Eigen::Vector3d center_tcp; double radius; };

// The manipulated object as the filter sees it: its name, sample points for the semantic barrier
// (the TCP itself is always checked) and spheres for environment collision; both in the TCP frame.
struct HeldObject {
  std::string name = "none";
  std::vector<Eigen::Vector3d> points_tcp;
  std::vector<HeldSphere> spheres;
};

inline constexpr int kHeldBody = kFrameTcp;   // body id of held-object spheres

class RobotSpheres {
 public:
  // kWithBaseCover adds spheres containing the base block (link0) for self-collision; the safety
  // filter uses them, the ground-truth checker does not (see robot_spheres.cpp).
  enum BaseCover { kCuroboBase, kWithBaseCover };
  explicit RobotSpheres(const HeldObject& held = {}, BaseCover base = kCuroboBase);

  // New state: centres now, Jacobians on first use (most spheres are far from everything). kin
  // must outlive the queries of this step.
  void update(const Fr3Kinematics& kin);

  int size() const { return static_cast<int>(local_.size()); }
  int num_robot_spheres() const { return num_robot_; }
  int body(int i) const { return body_[i]; }            // fr3::Body, or kHeldBody
  double radius(int i) const { return radius_[i]; }
  const Eigen::Vector3d& center(int i) const { return center_[i]; }
  const Jacobian3& jacobian(int i) const;
  // "link5s3" (the fourth sphere of link5), "held0": stable names for the log.
  const std::string& label(int i) const { return label_[i]; }

  // Bodies that carry spheres (link0..link7, hand, held), each with a ball around all of its
  // spheres, for pruning whole bodies before sphere pairs.
  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  int body_id(int k) const { return bodies_[k].body; }
  const std::vector<int>& body_spheres(int k) const { return bodies_[k].spheres; }
  double body_radius(int k) const { return bodies_[k].radius; }
  const Eigen::Vector3d& body_center(int k) const { return body_center_[k]; }

 private:
  int num_robot_ = 0;
  std::vector<int> body_;
  std::vector<int> frame_;
  std::vector<Eigen::Vector3d> local_;
  std::vector<double> radius_;
  std::vector<std::string> label_;
  std::vector<Eigen::Vector3d> center_;
  struct BodyBall { int body, frame; Eigen::Vector3d center_local; double radius; std::vector<int> spheres; };
  std::vector<BodyBall> bodies_;
  std::vector<Eigen::Vector3d> body_center_;
  const Fr3Kinematics* kin_ = nullptr;
  mutable std::vector<Jacobian3, Eigen::aligned_allocator<Jacobian3>> jacobian_;
  mutable std::vector<char> jacobian_valid_;
};

}  // namespace semsafe::filter
