#include "filter/barriers/self_collision_barrier.h"

#include <cmath>
#include <stdexcept>

namespace semsafe::filter {

SelfCollisionBarrier::SelfCollisionBarrier(const RobotSpheres& spheres, ClassK alpha, double activation_distance_m)
    : alpha_(alpha), activation_(activation_distance_m) {
  if (!alpha_.valid()) throw std::invalid_argument("self-collision barrier: invalid class-K function");
  if (!(activation_ >= 0.0)) throw std::invalid_argument("self-collision barrier: activation distance must be >= 0");
  // Pairs are stored body pair by body pair, so that a whole block can be skipped at once.
  for (int ka = 0; ka < spheres.num_bodies(); ++ka) {
    for (int kb = ka + 1; kb < spheres.num_bodies(); ++kb) {
      const int ba = spheres.body_id(ka), bb = spheres.body_id(kb);
      if (ba == kHeldBody || bb == kHeldBody || fr3::self_collision_excluded(ba, bb)) continue;
      const int group = add_group(std::string(fr3::body_name(ba)) + "_" + fr3::body_name(bb));
      Block block{ka, kb, static_cast<int>(pairs_.size()), 0};
      for (int i : spheres.body_spheres(ka)) {
        for (int j : spheres.body_spheres(kb)) {
          pairs_.push_back({i, j, group, spheres.radius(i) + spheres.radius(j), log_name(spheres.label(i) + "_" + spheres.label(j))});
        }
      }
      block.end = static_cast<int>(pairs_.size());
      blocks_.push_back(block);
    }
  }
}

int SelfCollisionBarrier::append_rows(BarrierStep& step) const {
  int kept = 0;
  for (const Block& block : blocks_) {
    const double reach = step.spheres.body_radius(block.body_a) + step.spheres.body_radius(block.body_b) + activation_;
    if ((step.spheres.body_center(block.body_a) - step.spheres.body_center(block.body_b)).squaredNorm() > reach * reach) continue;
    kept += append_block(block, step);
  }
  return kept;
}

int SelfCollisionBarrier::append_block(const Block& block, BarrierStep& step) const {
  int kept = 0;
  for (int tag = block.begin; tag < block.end; ++tag) {
    const Pair& p = pairs_[tag];
    const Eigen::Vector3d d = step.spheres.center(p.a) - step.spheres.center(p.b);
    const double reach = p.radii + activation_;
    const double dist2 = d.squaredNorm();
    if (dist2 > reach * reach) continue;
    const double dist = std::sqrt(dist2);
    const double h = dist - p.radii;
    record(step.group_h, p.group, h);
    // Coincident centres leave no direction: the zero row with b = -alpha(h) > 0 is infeasible,
    // which (correctly) ends in a safe stop rather than in an arbitrary escape direction.
    const Eigen::Vector3d n = dist > 1e-12 ? Eigen::Vector3d(d / dist) : Eigen::Vector3d::Zero();
    const RowVector7d a = n.transpose() * (step.spheres.jacobian(p.a) - step.spheres.jacobian(p.b));
    kept += step.rows.append(a, -alpha_(h), row_info(&p.name, p.group, h, tag));
  }
  return kept;
}

double SelfCollisionBarrier::row_value(int tag, const Fr3Kinematics&, const RobotSpheres& spheres) const {
  const Pair& p = pairs_[tag];
  return (spheres.center(p.a) - spheres.center(p.b)).norm() - p.radii;
}

void SelfCollisionBarrier::evaluate(const Fr3Kinematics&, const RobotSpheres& spheres, double* group_h) const {
  for (const Pair& p : pairs_) record(group_h, p.group, (spheres.center(p.a) - spheres.center(p.b)).norm() - p.radii);
}

}  // namespace semsafe::filter
