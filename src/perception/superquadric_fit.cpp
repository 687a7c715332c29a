#include "perception/superquadric_fit.h"

#include "perception/superquadric_residual.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace semsafe::perception {
namespace {

using geometry::Superquadric;

struct Start {
  Eigen::Matrix3d R0;
  Eigen::Vector3d center_local, scale;
};

void check_points(const std::vector<Eigen::Vector3d>& points, double margin_m) {
  if (points.size() < 4)
    throw std::invalid_argument("superquadric fit: needs at least 4 points, got " + std::to_string(points.size()));
  for (size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw std::invalid_argument("superquadric fit: point " + std::to_string(i) + " is not finite");
  if (!(margin_m >= 0.0) || !std::isfinite(margin_m))
    throw std::invalid_argument("superquadric fit: margin must be finite and >= 0");
}

// Principal axes (columns, right-handed) and the bounding box of the points in that frame.
Start principal_start(const std::vector<Eigen::Vector3d>& points, double scale_min) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Start s;
  s.R0 = eig.eigenvectors();
  if (s.R0.determinant() < 0) s.R0.col(0) *= -1.0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& p : points) {
    const Eigen::Vector3d q = s.R0.transpose() * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  s.center_local = 0.5 * (lo + hi);
  s.scale = (0.5 * (hi - lo)).cwiseMax(scale_min);
  return s;
}

// The same start with the superquadric z axis on principal axis `axis` (cyclic, keeps det +1).
Start permuted(const Start& s, int axis) {
  const int order[3][3] = {{1, 2, 0}, {2, 0, 1}, {0, 1, 2}};
  Start p;
  for (int c = 0; c < 3; ++c) {
    p.R0.col(c) = s.R0.col(order[axis][c]);
    p.center_local(c) = s.center_local(order[axis][c]);
    p.scale(c) = s.scale(order[axis][c]);
  }
  return p;
}

struct LocalFit {
  Superquadric sq;
  double cost = 0.0;
  int iterations = 0;
};

LocalFit solve_from(const Start& start, const std::vector<Eigen::Vector3d>& fit_points,
                    const SuperquadricFitOptions& o, int passes) {
  // Bounds around the principal-axes box of the points (see detail::FitBounds for why).
  detail::FitBounds bd;
  const Eigen::Vector3d half = start.scale;
  const Eigen::Vector3d slack = Eigen::Vector3d::Constant(o.bound_slack_m);
  bd.center_lo = start.center_local - o.center_bound_ratio * half - slack;
  bd.center_hi = start.center_local + o.center_bound_ratio * half + slack;
  bd.scale_lo = Eigen::Vector3d::Constant(o.scale_min_m);
  bd.scale_hi = (o.scale_bound_ratio * half + slack).cwiseMax(2.0 * o.scale_min_m).cwiseMin(o.scale_max_m);
  bd.eps_lo = o.eps_min;
  bd.eps_hi = o.eps_max;
  double gamma[3], alpha[3], w[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < 3; ++i) {
    gamma[i] = detail::unsquash(bd.center_lo(i), bd.center_hi(i), start.center_local(i));
    alpha[i] = detail::unsquash(bd.scale_lo(i), bd.scale_hi(i), std::min(start.scale(i), bd.scale_hi(i)));
  }
  const double eps0 = 0.5 * (o.eps_min + o.eps_max);
  double theta[2] = {detail::unsquash(o.eps_min, o.eps_max, eps0), detail::unsquash(o.eps_min, o.eps_max, eps0)};
  std::vector<Eigen::Vector3d> local;
  local.reserve(fit_points.size());
  for (const auto& p : fit_points) local.push_back(start.R0.transpose() * p);
  ceres::Problem problem;
  auto* residuals = new detail::SurfaceResiduals(std::move(local), o.huber_m, bd);
  problem.AddResidualBlock(residuals, nullptr, gamma, w, alpha, theta);
  const double* params[4] = {gamma, w, alpha, theta};
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = o.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.function_tolerance = 1e-5;
  options.parameter_tolerance = 1e-5;
  // Passes: the distance normalisation 1/|grad F| is frozen within a solve and refreshed at
  // the first solution (a fixed-point iteration; the second pass converges in a few steps).
  ceres::Solver::Summary summary;
  int iterations = 0;
  for (int pass = 0; pass < passes; ++pass) {
    residuals->set_weights(residuals->gradient_weights(params));
    ceres::Solve(options, &problem, &summary);
    iterations += static_cast<int>(summary.iterations.size());
  }

  LocalFit fit;
  Eigen::Matrix3d Rw;
  ceres::AngleAxisToRotationMatrix(w, ceres::ColumnMajorAdapter3x3(Rw.data()));
  fit.sq.rotation = start.R0 * Rw;
  Eigen::Vector3d center_local;
  for (int i = 0; i < 3; ++i) {
    center_local(i) = detail::squash(bd.center_lo(i), bd.center_hi(i), gamma[i]);
    fit.sq.scale(i) = detail::squash(bd.scale_lo(i), bd.scale_hi(i), alpha[i]);
  }
  fit.sq.center = start.R0 * center_local;
  fit.sq.eps1 = detail::squash(o.eps_min, o.eps_max, theta[0]);
  fit.sq.eps2 = detail::squash(o.eps_min, o.eps_max, theta[1]);
  fit.cost = summary.final_cost;
  fit.iterations = iterations;
  if (!fit.sq.center.allFinite() || !fit.sq.rotation.allFinite() || !std::isfinite(fit.cost)) fit.cost = 1e300;
  return fit;
}

std::vector<Eigen::Vector3d> fit_subset(const std::vector<Eigen::Vector3d>& points, const SuperquadricFitOptions& o) {
  if (static_cast<int>(points.size()) <= o.max_fit_points) return points;
  std::vector<size_t> idx(points.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::mt19937_64 rng(o.seed);
  std::shuffle(idx.begin(), idx.end(), rng);
  std::vector<Eigen::Vector3d> subset;
  subset.reserve(static_cast<size_t>(o.max_fit_points));
  for (int i = 0; i < o.max_fit_points; ++i) subset.push_back(points[idx[static_cast<size_t>(i)]]);
  return subset;
}

}  // namespace

double scale_factor_to_contain(const Superquadric& sq, const Eigen::Vector3d& x) {
  const Eigen::Vector3d t = sq.rotation.transpose() * (x - sq.center);
  const Eigen::Vector3d u = t.cwiseAbs().cwiseQuotient(sq.scale);
  const double m = u.maxCoeff();
  if (!(m > 0.0)) return 0.0;
  // F is homogeneous of degree 1: F(u) = m F(u/m), and u/m <= 1 cannot overflow.
  const Eigen::Vector3d v = u / m;
  const double g = std::pow(std::pow(v.x(), 2.0 / sq.eps2) + std::pow(v.y(), 2.0 / sq.eps2), sq.eps2 / sq.eps1) +
                   std::pow(v.z(), 2.0 / sq.eps1);
  return m * std::pow(g, sq.eps1 / 2.0);
}

double radial_distance(const Superquadric& sq, const Eigen::Vector3d& x) {
  const double F = scale_factor_to_contain(sq, x);
  const double r = (x - sq.center).norm();
  return F > 0.0 ? r * (1.0 - 1.0 / F) : -sq.scale.minCoeff();
}

SuperquadricFit fit_superquadric(const std::vector<Eigen::Vector3d>& points, double margin_m,
                                 const SuperquadricFitOptions& options) {
  check_points(points, margin_m);
  const std::vector<Eigen::Vector3d> subset = fit_subset(points, options);
  const Start base = principal_start(subset, options.scale_min_m);
  LocalFit best;
  best.cost = std::numeric_limits<double>::infinity();
  const int first_axis = options.try_all_axes ? 0 : 2;
  for (int axis = first_axis; axis < 3; ++axis) {
    LocalFit f = solve_from(permuted(base, axis), subset, options, 2);
    if (f.cost < best.cost) best = f;
  }
  if (!std::isfinite(best.cost)) {
    // Every start diverged: fall back to the principal-axes box, which is still a valid envelope shape.
    best.sq.rotation = base.R0;
    best.sq.center = base.R0 * base.center_local;
    best.sq.scale = base.scale;
    best.sq.eps1 = best.sq.eps2 = options.eps_min;
  }

  SuperquadricFit out;
  out.raw = best.sq;
  out.iterations = best.iterations;
  double sum_sq = 0.0;
  for (const auto& p : subset) sum_sq += std::pow(radial_distance(out.raw, p), 2);
  out.rms_residual_m = std::sqrt(sum_sq / static_cast<double>(subset.size()));

  // Conservative growth, two candidates, the smaller volume wins: the smallest uniform factor s
  // (scale *= s) and the smallest common addition d (scale += d) that put every point inside.
  // Scaling suits points beyond a long axis; adding suits a thin slab whose faces carry noise,
  // which scaling would turn into a large growth of the long axes.
  // Growing only enlarges the set, so only points outside raw need checking.
  double s = 1.0;
  std::vector<Eigen::Vector3d> outside;
  for (const auto& p : points) {
    const double f = scale_factor_to_contain(out.raw, p);
    if (f >= 1.0 - 1e-9 || out.raw.inside_outside(p) > 1.0) outside.push_back(p);
    s = std::max(s, f);
  }
  auto all_inside = [&outside](const Superquadric& sq) {
    for (const auto& p : outside)
      if (sq.inside_outside(p) > 1.0) return false;
    return true;
  };
  Superquadric scaled = out.raw, added = out.raw;
  scaled.scale = out.raw.scale * (s * (1.0 + 1e-9));
  for (int guard = 0; !all_inside(scaled); ++guard) {
    if (guard == 50) throw std::logic_error("superquadric fit: conservative growth did not converge");
    scaled.scale *= 1.0 + 1e-6;
  }
  if (s > 1.0) {
    // Bisection on d in [0, the scaled candidate's largest addition], which is feasible: every
    // half-extent of raw + d_hi is at least the scaled one.
    // Points inside at the lower bound stay inside at the answer, so they leave the search.
    double lo = 0.0, hi = (scaled.scale - out.raw.scale).maxCoeff();
    std::vector<Eigen::Vector3d> live = outside, still_out;
    for (int it = 0; it < 30 && !live.empty(); ++it) {
      const double mid = 0.5 * (lo + hi);
      added.scale = out.raw.scale.array() + mid;
      still_out.clear();
      for (const auto& p : live)
        if (added.inside_outside(p) > 1.0) still_out.push_back(p);
      if (still_out.empty()) {
        hi = mid;
      } else {
        lo = mid;
        live.swap(still_out);
      }
    }
    added.scale = out.raw.scale.array() + hi;
  }
  out.enclosing = (s > 1.0 && added.volume() < scaled.volume() && all_inside(added)) ? added : scaled;
  out.growth_factor = out.enclosing.scale.cwiseQuotient(out.raw.scale).maxCoeff();
  out.max_growth_m = (out.enclosing.scale - out.raw.scale).maxCoeff();
  out.envelope = out.enclosing.inflated(margin_m);
  return out;
}

SuperquadricFit CeresSuperquadricFitter::fit_with_report(const envelopes::PointSet& points, double margin_m) const {
  return fit_superquadric(points, margin_m, options_);
}

geometry::Superquadric CeresSuperquadricFitter::fit(const envelopes::PointSet& points, double margin_m) const {
  return fit_with_report(points, margin_m).envelope;
}

}  // namespace semsafe::perception
