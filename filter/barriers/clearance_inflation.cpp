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

// Whether s contains every point; if not, the points it does contain are removed. Growing a
// superquadric only adds to it (g decreases in every scale), so once a growth k fails (k becomes
// the search's lower end) the points inside it are inside every growth still to be tried, and the
// remaining checks shrink to the few bulging points.
bool contains_all_else_drop(const geometry::Superquadric& s, std::vector<Eigen::Vector3d>& points) {
  std::vector<char> inside(points.size());
  bool all = true;
  for (std::size_t i = 0; i < points.size(); ++i) all &= (inside[i] = s.inside_outside(points[i]) <= 1.0);
  if (all) return true;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!inside[i]) points[kept++] = points[i];
  points.resize(kept);
  return false;
}

}  // namespace

ClearanceInflator::ClearanceInflator(const geometry::Superquadric& s) : s_(s) {
  surface_.reserve(kLatitudes * kLongitudes + 2);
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
      surface_.push_back(p);
      gradient_.push_back(grad);
      gradient_norm_.push_back(norm);
    }
  }
}

std::vector<Eigen::Vector3d> ClearanceInflator::offset_surface(double r) const {
  std::vector<Eigen::Vector3d> out(surface_.size());
  for (std::size_t i = 0; i < surface_.size(); ++i) out[i] = surface_[i] + r * gradient_[i] / gradient_norm_[i];
  return out;
}

geometry::Superquadric ClearanceInflator::inflate(double r) const {
  if (!(r > 0.0)) return s_;
  std::vector<Eigen::Vector3d> outside = offset_surface(r);   // not inside the lower end's growth
  if (contains_all_else_drop(s_.inflated(r), outside)) return s_.inflated(kSamplingAllowance * r);
  double lo = 1.0, hi = 2.0;
  while (hi < 1e3 && !contains_all_else_drop(s_.inflated(hi * r), outside)) {
    lo = hi;
    hi *= 2.0;
  }
  for (int it = 0; it < 12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (contains_all_else_drop(s_.inflated(mid * r), outside) ? hi : lo) = mid;
  }
  return s_.inflated(kSamplingAllowance * hi * r);
}

geometry::Superquadric inflate_for_clearance(const geometry::Superquadric& s, double r) {
  if (!(r > 0.0)) return s;
  return ClearanceInflator(s).inflate(r);
}

}  // namespace semsafe::filter
