// Helpers for the barrier tests: rows of one barrier at a configuration, keyed by row name, with
// a velocity box so wide that no row counts as redundant.
#pragma once

#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "filter/barriers/barrier.h"

namespace semsafe::filter::testing {

struct RowAt { RowVector7d a; double b; double h; int group; };

inline Vector7d to_vector(const fr3::JointArray& a) { return Eigen::Map<const Vector7d>(a.data()); }

inline std::map<std::string, RowAt> rows_at(const Barrier& barrier, const Vector7d& q, const HeldObject& held = {},
                                            std::vector<double>* group_h = nullptr) {
  Fr3Kinematics kin;
  kin.update(q);
  RobotSpheres spheres(held);
  spheres.update(kin);
  ConstraintRows rows;
  rows.reserve(barrier.max_rows());
  rows.begin(Vector7d::Constant(-1e6), Vector7d::Constant(1e6));
  std::vector<double> groups(static_cast<std::size_t>(barrier.group_offset() + barrier.num_groups()),
                             std::numeric_limits<double>::infinity());
  BarrierStep step{kin, spheres, rows, groups.data()};
  barrier.append_rows(step);
  std::map<std::string, RowAt> out;
  for (int i = 0; i < rows.size(); ++i) {
    out[*rows.info(i).name] = {rows.row(i), rows.rhs(i), rows.info(i).h, rows.info(i).group};
    // The row's value can be recomputed from its tag (the filter's discrete-time correction).
    EXPECT_DOUBLE_EQ(barrier.row_value(rows.info(i).tag, kin, spheres), rows.info(i).h) << *rows.info(i).name;
  }
  if (group_h) *group_h = groups;
  return out;
}

inline std::vector<double> evaluate_at(const Barrier& barrier, const Vector7d& q, const HeldObject& held = {}) {
  Fr3Kinematics kin;
  kin.update(q);
  RobotSpheres spheres(held);
  spheres.update(kin);
  std::vector<double> groups(static_cast<std::size_t>(barrier.group_offset() + barrier.num_groups()),
                             std::numeric_limits<double>::infinity());
  barrier.evaluate(kin, spheres, groups.data());
  return groups;
}

// Every kept row's a equals the finite-difference derivative of its h along each joint.
inline void expect_rows_match_finite_differences(const Barrier& barrier, const Vector7d& q, double tol,
                                                 const HeldObject& held = {}) {
  const auto rows = rows_at(barrier, q, held);
  ASSERT_FALSE(rows.empty());
  const double step = 1e-6;
  for (int j = 0; j < 7; ++j) {
    Vector7d qp = q, qm = q;
    qp[j] += step;
    qm[j] -= step;
    const auto plus = rows_at(barrier, qp, held), minus = rows_at(barrier, qm, held);
    for (const auto& [name, row] : rows) {
      if (!plus.count(name) || !minus.count(name)) continue;
      const double fd = (plus.at(name).h - minus.at(name).h) / (2 * step);
      EXPECT_NEAR(row.a[j], fd, tol * (1.0 + std::fabs(fd))) << name << " joint " << j;
    }
  }
}

}  // namespace semsafe::filter::testing
