// Self-collision CBFs between the spheres of body pairs that fr3::self_collision_excluded() does
// not exclude: h = ||c_a - c_b|| - r_a - r_b (m), hdot = n'(J_a - J_b) u with n the unit vector
// from b to a. Pairs farther apart than the activation distance give no row. Held-object spheres
// are not checked against the arm. Pruning first skips body pairs whose bounding balls are apart by
// more than the activation distance. Rows: h_self_<sphere a>_<sphere b>; groups h_self_<body a>_<body b>.
#pragma once

#include <string>
#include <vector>

#include "filter/barriers/barrier.h"

namespace semsafe::filter {

class SelfCollisionBarrier : public Barrier {
 public:
  SelfCollisionBarrier(const RobotSpheres& spheres, ClassK alpha, double activation_distance_m);

  BarrierKind kind() const override { return BarrierKind::kSelf; }
  int max_rows() const override { return static_cast<int>(pairs_.size()); }
  int append_rows(BarrierStep& step) const override;
  void evaluate(const Fr3Kinematics& kin, const RobotSpheres& spheres, double* group_h) const override;
  double row_value(int tag, const Fr3Kinematics& kin, const RobotSpheres& spheres) const override;

  int num_pairs() const { return static_cast<int>(pairs_.size()); }

 private:
  struct Pair { int a, b, group; double radii; std::string name; };
  struct Block { int body_a, body_b, begin, end; };   // body indices of RobotSpheres, pair range
  int append_block(const Block& block, BarrierStep& step) const;
  std::vector<Pair> pairs_;
  std::vector<Block> blocks_;
  ClassK alpha_;
  double activation_;
};

}  // namespace semsafe::filter
