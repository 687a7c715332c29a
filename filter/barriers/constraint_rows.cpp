#include "filter/barriers/constraint_rows.h"

#include <stdexcept>

namespace semsafe::filter {

const char* to_string(BarrierKind k) {
  switch (k) {
    case BarrierKind::kSemantic: return "sem";
    case BarrierKind::kEnvironment: return "env";
    case BarrierKind::kSelf: return "self";
    case BarrierKind::kLimit: return "lim";
  }
  return "unknown";
}

void ConstraintRows::reserve(int capacity) {
  A_.setZero(capacity, 7);
  b_.setZero(capacity);
  info_.assign(static_cast<std::size_t>(capacity), RowInfo{BarrierKind::kLimit, nullptr, -1, 0.0, -1, -1});
  count_ = 0;
  candidates_ = 0;
}

void ConstraintRows::begin(const Eigen::Matrix<double, 7, 1>& u_min, const Eigen::Matrix<double, 7, 1>& u_max) {
  u_min_ = u_min;
  u_max_ = u_max;
  count_ = 0;
  candidates_ = 0;
}

bool ConstraintRows::append(const RowVector7d& a, double b, const RowInfo& info) {
  ++candidates_;
  // Smallest a u over the box: a row that holds there holds for every admissible u.
  double lowest = 0.0;
  for (int j = 0; j < 7; ++j) lowest += a[j] >= 0.0 ? a[j] * u_min_[j] : a[j] * u_max_[j];
  if (lowest >= b) return false;
  if (count_ >= capacity()) throw std::length_error("ConstraintRows: more rows than reserved");
  A_.row(count_) = a;
  b_[count_] = b;
  info_[static_cast<std::size_t>(count_)] = info;
  ++count_;
  return true;
}

}  // namespace semsafe::filter
