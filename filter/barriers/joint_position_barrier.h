// Joint-position CBFs h = q_j - (q_min_j + margin) and h = (q_max_j - margin) - q_j (rad), with
// hdot = +-u_j. Rows: h_lim_q<j>_min / h_lim_q<j>_max, joints numbered 1..7 as in the FR3 docs.
#pragma once

#include <string>
#include <vector>

#include "filter/barriers/barrier.h"

namespace semsafe::filter {

class JointPositionBarrier : public Barrier {
 public:
  JointPositionBarrier(ClassK alpha, double margin_rad);

  BarrierKind kind() const override { return BarrierKind::kLimit; }
  int max_rows() const override { return 2 * fr3::kDof; }
  int append_rows(BarrierStep& step) const override;
  void evaluate(const Fr3Kinematics& kin, const RobotSpheres& spheres, double* group_h) const override;
  double row_value(int tag, const Fr3Kinematics& kin, const RobotSpheres& spheres) const override;

  double h_min(int j, double q) const { return q - (fr3::kQMin[j] + margin_); }
  double h_max(int j, double q) const { return (fr3::kQMax[j] - margin_) - q; }

 private:
  ClassK alpha_;
  double margin_;
  std::vector<std::string> names_;   // 2j: min, 2j+1: max
};

}  // namespace semsafe::filter
