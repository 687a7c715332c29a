#include "filter/barriers/joint_position_barrier.h"

#include <stdexcept>

namespace semsafe::filter {

JointPositionBarrier::JointPositionBarrier(ClassK alpha, double margin_rad) : alpha_(alpha), margin_(margin_rad) {
  if (!alpha_.valid()) throw std::invalid_argument("joint position barrier: invalid class-K function");
  if (!(margin_ >= 0.0 && margin_ < 0.2)) throw std::invalid_argument("joint position barrier: margin must be in [0, 0.2) rad");
  for (int j = 0; j < fr3::kDof; ++j) {
    for (const char* side : {"_min", "_max"}) {
      const std::string name = "q" + std::to_string(j + 1) + side;
      add_group(name);
      names_.push_back(log_name(name));
    }
  }
}

int JointPositionBarrier::append_rows(BarrierStep& step) const {
  int kept = 0;
  const Vector7d& q = step.kin.q();
  for (int j = 0; j < fr3::kDof; ++j) {
    const double lo = h_min(j, q[j]), hi = h_max(j, q[j]);
    record(step.group_h, 2 * j, lo);
    record(step.group_h, 2 * j + 1, hi);
    const RowVector7d e = RowVector7d::Unit(j);
    kept += step.rows.append(e, -alpha_(lo), row_info(&names_[2 * j], 2 * j, lo, 2 * j));
    kept += step.rows.append(-e, -alpha_(hi), row_info(&names_[2 * j + 1], 2 * j + 1, hi, 2 * j + 1));
  }
  return kept;
}

double JointPositionBarrier::row_value(int tag, const Fr3Kinematics& kin, const RobotSpheres&) const {
  const int j = tag / 2;
  return tag % 2 == 0 ? h_min(j, kin.q()[j]) : h_max(j, kin.q()[j]);
}

void JointPositionBarrier::evaluate(const Fr3Kinematics& kin, const RobotSpheres&, double* group_h) const {
  for (int j = 0; j < fr3::kDof; ++j) {
    record(group_h, 2 * j, h_min(j, kin.q()[j]));
    record(group_h, 2 * j + 1, h_max(j, kin.q()[j]));
  }
}

}  // namespace semsafe::filter
