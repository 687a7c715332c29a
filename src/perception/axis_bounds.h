// Running bounds of points projected on three axes, in plain scalars: Eigen's 3-vector product and
// min/max compiled here to store-forwarding stalls that cost a fifth of the part split's time.
#pragma once

#include <Eigen/Core>

#include <algorithm>

namespace semsafe::perception {

class AxisBounds {
 public:
  // Projections on the columns of `axes`; the identity gives world-axis bounds.
  explicit AxisBounds(const Eigen::Matrix3d& axes)
      : a00_(axes(0, 0)), a10_(axes(1, 0)), a20_(axes(2, 0)), a01_(axes(0, 1)), a11_(axes(1, 1)), a21_(axes(2, 1)),
        a02_(axes(0, 2)), a12_(axes(1, 2)), a22_(axes(2, 2)) {}

  // The same sums as Eigen's axes.transpose() * p (terms left to right), so results are unchanged.
  void add(const Eigen::Vector3d& p) {
    const double x = p.x(), y = p.y(), z = p.z();
    const double q0 = a00_ * x + a10_ * y + a20_ * z;
    const double q1 = a01_ * x + a11_ * y + a21_ * z;
    const double q2 = a02_ * x + a12_ * y + a22_ * z;
    lo0_ = std::min(lo0_, q0), hi0_ = std::max(hi0_, q0);
    lo1_ = std::min(lo1_, q1), hi1_ = std::max(hi1_, q1);
    lo2_ = std::min(lo2_, q2), hi2_ = std::max(hi2_, q2);
  }
  Eigen::Vector3d lo() const { return {lo0_, lo1_, lo2_}; }
  Eigen::Vector3d hi() const { return {hi0_, hi1_, hi2_}; }

 private:
  double a00_, a10_, a20_, a01_, a11_, a21_, a02_, a12_, a22_;
  double lo0_ = 1e300, lo1_ = 1e300, lo2_ = 1e300;
  double hi0_ = -1e300, hi1_ = -1e300, hi2_ = -1e300;
};

}  // namespace semsafe::perception
