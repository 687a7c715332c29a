#include "filter/barriers/clearance_inflation.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace semsafe::filter {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kLatitudes = 24;
constexpr int kLongitudes = 48;
constexpr double kSamplingAllowance = 1.02;

double signed_pow(double c, double e) { return (c < 0 ? -1.0 : 1.0) * std::pow(std::fabs(c), e); }

// Points p + r n on the offset surface, n the outward unit normal at surface point p.
std::vector<Eigen::Vector3d> offset_surface(const geometry::Superquadric& s, double r) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(kLatitudes * kLongitudes + 2);
  Eigen::Vector3d grad;
  for (int i = 0; i <= kLatitudes; ++i) {
    const double eta = -kPi / 2 + kPi * i / kLatitudes;
    const int n_lon = (i == 0 || i == kLatitudes) ? 1 : kLongitudes;
    for (int j = 0; j < n_lon; ++j) {
      const double omega = -kPi + 2 * kPi * (j + 0.5) / kLongitudes;
      const Eigen::Vector3d local(s.scale.x() * signed_pow(std::cos(eta), s.eps1) * signed_pow(std::cos(omega), s.eps2),
                                  s.scale.y() * signed_pow(std::cos(eta), s.eps1) * signed_pow(std::sin(omega), s.eps2),
                                  s.scale.z() * signed_pow(std::sin(eta), s.eps1));
      const Eigen::Vector3d p = s.center + s.rotation * local;
      s.inside_outside(p, grad);
      const double norm = grad.norm();
      if (!(norm > 0.0) || !std::isfinite(norm)) continue;
      out.push_back(p + r * grad / norm);
    }
  }
  return out;
}

bool contains_all(const geometry::Superquadric& s, const std::vector<Eigen::Vector3d>& points) {
  return std::all_of(points.begin(), points.end(), [&](const Eigen::Vector3d& p) { return s.inside_outside(p) <= 1.0; });
}

}  // namespace

geometry::Superquadric inflate_for_clearance(const geometry::Superquadric& s, double r) {
  if (!(r > 0.0)) return s;
  const std::vector<Eigen::Vector3d> offset = offset_surface(s, r);
  if (contains_all(s.inflated(r), offset)) return s.inflated(kSamplingAllowance * r);
  double lo = 1.0, hi = 2.0;
  while (!contains_all(s.inflated(hi * r), offset) && hi < 1e3) {
    lo = hi;
    hi *= 2.0;
  }
  for (int it = 0; it < 12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (contains_all(s.inflated(mid * r), offset) ? hi : lo) = mid;
  }
  return s.inflated(kSamplingAllowance * hi * r);
}

}  // namespace semsafe::filter
