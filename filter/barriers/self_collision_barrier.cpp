#include "filter/barriers/self_collision_barrier.h"

#include <cmath>
#include <stdexcept>

namespace semsafe::filter {

SelfCollisionBarrier::SelfCollisionBarrier(const RobotSpheres& spheres, ClassK alpha, double activation_distance_m)
    : alpha_(alpha), activation_(activation_distance_m) {
  if (!alpha_.valid()) throw std::invalid_argument("self-collision barrier: invalid class-K function");
  if (!(activation_ >= 0.0)) throw std::invalid_argument("self-collision barrier: activation distance must be >= 0");
  const int n = spheres.num_robot_spheres();
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const int bi = spheres.body(i), bj = spheres.body(j);
      if (fr3::self_collision_excluded(bi, bj)) continue;
      const int group = find_or_add_group(std::string(fr3::body_name(bi)) + "_" + fr3::body_name(bj));
      pairs_.push_back({i, j, group, spheres.radius(i) + spheres.radius(j),
                        log_name(spheres.label(i) + "_" + spheres.label(j))});
    }
  }
}

int SelfCollisionBarrier::append_rows(BarrierStep& step) const {
  int kept = 0;
  for (int tag = 0; tag < static_cast<int>(pairs_.size()); ++tag) {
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
