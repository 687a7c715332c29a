#include "envelopes/bounding_fitter.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "envelopes/point_ops.h"

namespace semsafe::envelopes {
namespace {

constexpr double kCubeHullInradius = 0.8864518862828913;   // see point_ops.h

Eigen::Matrix3d principal_frame(const PointSet& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0) R.col(0) = -R.col(0);
  return R;
}

Eigen::Matrix3d gravity_yaw_frame(const PointSet& points) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p.head<2>();
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : points) cov += (p.head<2>() - mean) * (p.head<2>() - mean).transpose();
  const double yaw = 0.5 * std::atan2(2 * cov(0, 1), cov(0, 0) - cov(1, 1));
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

BoundingSuperquadricFitter::BoundingSuperquadricFitter(BoundingFitSettings settings) : settings_(settings) {
  if (!(settings_.eps1 >= 0.1 && settings_.eps1 <= 2.0 && settings_.eps2 >= 0.1 && settings_.eps2 <= 2.0)) {
    throw std::invalid_argument("BoundingSuperquadricFitter: exponents must lie in [0.1, 2]");
  }
  if (!(settings_.min_half_extent_m > 0.0)) throw std::invalid_argument("BoundingSuperquadricFitter: min_half_extent_m must be > 0");
}

geometry::Superquadric BoundingSuperquadricFitter::fit_in_frame(const PointSet& points, double reach,
                                                                const Eigen::Matrix3d& R) const {
  // The 26 growth offsets in the frame's coordinates, and their largest extent per axis.
  std::vector<Eigen::Vector3d> offsets;
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) {
        if (x == 0 && y == 0 && z == 0) continue;
        offsets.push_back(reach * (R.transpose() * Eigen::Vector3d(x, y, z).normalized()));
        extent = extent.cwiseMax(offsets.back().cwiseAbs());
      }
  std::vector<Eigen::Vector3d> local(points.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i < points.size(); ++i) {
    local[i] = R.transpose() * points[i];
    lo = lo.cwiseMin(local[i] - extent);
    hi = hi.cwiseMax(local[i] + extent);
  }
  geometry::Superquadric s;   // in frame coordinates until the end
  s.center = 0.5 * (lo + hi);
  s.scale = (0.5 * (hi - lo)).cwiseMax(settings_.min_half_extent_m);
  s.eps1 = settings_.eps1;
  s.eps2 = settings_.eps2;

  // Largest g over the grown points. g grows with every |t_i|, so g(|t - c| + extent) bounds the
  // grown points of one input point from above; points whose bound is below the current maximum
  // cannot raise it and are skipped (exact, not a sample).
  std::vector<std::pair<double, std::size_t>> bound(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    bound[i] = {s.inside_outside(s.center + (local[i] - s.center).cwiseAbs() + extent), i};
  }
  std::sort(bound.begin(), bound.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  double g_max = 0.0;
  for (const auto& [upper, i] : bound) {
    if (upper <= g_max) break;
    for (const auto& d : offsets) g_max = std::max(g_max, s.inside_outside(local[i] + d));
  }
  // Exact rescaling (g is homogeneous of degree -2/eps1 in the scales), plus a hair for rounding.
  s.scale *= std::max(1.0, std::pow(g_max, s.eps1 / 2.0)) * (1.0 + 1e-9);
  s.rotation = R;
  s.center = R * s.center;
  return s;
}

geometry::Superquadric BoundingSuperquadricFitter::fit(const PointSet& points, double margin_m) const {
  check_points(points, "BoundingSuperquadricFitter::fit");
  if (!(margin_m >= 0.0) || !std::isfinite(margin_m)) throw std::invalid_argument("BoundingSuperquadricFitter::fit: margin must be finite and >= 0");
  const double reach = margin_m / kCubeHullInradius;
  switch (settings_.frame) {
    case FitFrame::kAxisAligned: return fit_in_frame(points, reach, Eigen::Matrix3d::Identity());
    case FitFrame::kGravityYaw: return fit_in_frame(points, reach, gravity_yaw_frame(points));
    case FitFrame::kPrincipal: return fit_in_frame(points, reach, principal_frame(points));
    case FitFrame::kBest: break;
  }
  geometry::Superquadric best = fit_in_frame(points, reach, Eigen::Matrix3d::Identity());
  for (const Eigen::Matrix3d& R : {gravity_yaw_frame(points), principal_frame(points)}) {
    const geometry::Superquadric candidate = fit_in_frame(points, reach, R);
    if (candidate.volume() < best.volume()) best = candidate;
  }
  return best;
}

}  // namespace semsafe::envelopes
