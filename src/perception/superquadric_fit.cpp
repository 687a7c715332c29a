#include "perception/superquadric_fit.h"

#include "perception/axis_bounds.h"
#include "perception/superquadric_residual.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <unordered_set>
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
  // Mean and scatter in one pass (shifted by the first point against cancellation).
  const Eigen::Vector3d ref = points.front();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - ref;
    sum += d;
    xx += d.x() * d.x(), xy += d.x() * d.y(), xz += d.x() * d.z(), yy += d.y() * d.y(), yz += d.y() * d.z(), zz += d.z() * d.z();
  }
  const double n = static_cast<double>(points.size());
  const Eigen::Vector3d c = sum / n;
  Eigen::Matrix3d cov;
  cov << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  cov -= n * c * c.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Start s;
  s.R0 = eig.eigenvectors();
  if (s.R0.determinant() < 0) s.R0.col(0) *= -1.0;
  AxisBounds box(s.R0);
  for (const auto& p : points) box.add(p);
  const Eigen::Vector3d lo = box.lo(), hi = box.hi();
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

// One Levenberg-Marquardt fit from one start, resumable: the starts are first run briefly, and
// only the most promising one is run to convergence (a third of the iterations of running all).
class StartSolve {
 public:
  StartSolve(const Start& start, const std::vector<Eigen::Vector3d>& fit_points, const SuperquadricFitOptions& o)
      : start_(start), o_(o) {
    // Bounds around the principal-axes box of the points (see detail::FitBounds for why).
    const Eigen::Vector3d half = start.scale;
    const Eigen::Vector3d slack = Eigen::Vector3d::Constant(o.bound_slack_m);
    bd_.center_lo = start.center_local - o.center_bound_ratio * half - slack;
    bd_.center_hi = start.center_local + o.center_bound_ratio * half + slack;
    bd_.scale_lo = Eigen::Vector3d::Constant(o.scale_min_m);
    bd_.scale_hi = (o.scale_bound_ratio * half + slack).cwiseMax(2.0 * o.scale_min_m).cwiseMin(o.scale_max_m);
    bd_.eps_lo = o.eps_min;
    bd_.eps_hi = o.eps_max;
    for (int i = 0; i < 3; ++i) {
      gamma_[i] = detail::unsquash(bd_.center_lo(i), bd_.center_hi(i), start.center_local(i));
      alpha_[i] = detail::unsquash(bd_.scale_lo(i), bd_.scale_hi(i), std::min(start.scale(i), bd_.scale_hi(i)));
    }
    const double eps0 = 0.5 * (o.eps_min + o.eps_max);
    theta_[0] = theta_[1] = detail::unsquash(o.eps_min, o.eps_max, eps0);
    std::vector<Eigen::Vector3d> local;
    local.reserve(fit_points.size());
    for (const auto& p : fit_points) local.push_back(start.R0.transpose() * p);
    residuals_ = new detail::SurfaceResiduals(std::move(local), o.huber_m, bd_);
    problem_.AddResidualBlock(residuals_, nullptr, gamma_, w_, alpha_, theta_);
  }
  StartSolve(const StartSolve&) = delete;
  StartSolve& operator=(const StartSolve&) = delete;

  // Passes: the distance normalisation 1/|grad F| is frozen within a solve and refreshed at the
  // previous solution (a fixed-point iteration; a second pass converges in a few steps).
  void run(int passes, int max_iterations) {
    ceres::Solver::Options options;
    options.minimizer_type = ceres::TRUST_REGION;
    options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;   // 11 parameters: the normal equations are tiny
    options.max_num_iterations = max_iterations;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    options.function_tolerance = 1e-4;
    options.parameter_tolerance = 1e-5;
    const double* params[4] = {gamma_, w_, alpha_, theta_};
    for (int pass = 0; pass < passes; ++pass) {
      residuals_->set_weights(residuals_->gradient_weights(params));
      ceres::Solver::Summary summary;
      ceres::Solve(options, &problem_, &summary);
      iterations_ += static_cast<int>(summary.iterations.size());
      cost_ = summary.final_cost;
    }
  }

  double cost() const { return std::isfinite(cost_) ? cost_ : 1e300; }

  LocalFit result() const {
    LocalFit fit;
    Eigen::Matrix3d Rw;
    ceres::AngleAxisToRotationMatrix(w_, ceres::ColumnMajorAdapter3x3(Rw.data()));
    fit.sq.rotation = start_.R0 * Rw;
    Eigen::Vector3d center_local;
    for (int i = 0; i < 3; ++i) {
      center_local(i) = detail::squash(bd_.center_lo(i), bd_.center_hi(i), gamma_[i]);
      fit.sq.scale(i) = detail::squash(bd_.scale_lo(i), bd_.scale_hi(i), alpha_[i]);
    }
    fit.sq.center = start_.R0 * center_local;
    fit.sq.eps1 = detail::squash(o_.eps_min, o_.eps_max, theta_[0]);
    fit.sq.eps2 = detail::squash(o_.eps_min, o_.eps_max, theta_[1]);
    fit.cost = cost();
    fit.iterations = iterations_;
    if (!fit.sq.center.allFinite() || !fit.sq.rotation.allFinite()) fit.cost = 1e300;
    return fit;
  }

 private:
  Start start_;
  SuperquadricFitOptions o_;
  detail::FitBounds bd_;
  double gamma_[3], w_[3] = {0.0, 0.0, 0.0}, alpha_[3], theta_[2];
  detail::SurfaceResiduals* residuals_ = nullptr;   // owned by problem_
  ceres::Problem problem_;
  double cost_ = 1e300;
  int iterations_ = 0;
};

std::vector<Eigen::Vector3d> fit_subset(const std::vector<Eigen::Vector3d>& points, const SuperquadricFitOptions& o) {
  if (static_cast<int>(points.size()) <= o.max_fit_points) return points;
  // Floyd's sampling of k distinct indices: no index array over a large cloud (fresh pages are
  // costly here).
  const size_t n = points.size(), k = static_cast<size_t>(o.max_fit_points);
  std::mt19937_64 rng(o.seed);
  std::unordered_set<size_t> chosen;
  chosen.reserve(2 * k);
  std::vector<Eigen::Vector3d> subset;
  subset.reserve(k);
  for (size_t j = n - k; j < n; ++j) {
    const size_t t = std::uniform_int_distribution<size_t>(0, j)(rng);
    const size_t pick = chosen.insert(t).second ? t : (chosen.insert(j), j);
    subset.push_back(points[pick]);
  }
  return subset;
}

// Principal-axes half-extents of a large flat or a slender part (see SuperquadricFitOptions).
bool is_box_shaped(const Eigen::Vector3d& half, const SuperquadricFitOptions& o) {
  Eigen::Vector3d h = half;
  std::sort(h.data(), h.data() + 3);
  const bool large_flat = o.box_min_half_extent_m > 0.0 && h(1) >= o.box_min_half_extent_m && h(0) <= o.box_max_flatness * h(1);
  const bool slender = o.box_max_slenderness > 0.0 && h(1) <= o.box_max_slenderness * h(2);
  return large_flat || slender;
}

LocalFit fit_lm(const Start& base, const std::vector<Eigen::Vector3d>& subset, const SuperquadricFitOptions& options) {
  // Each start gets a short first pass; the best one is then refined to convergence.
  std::vector<std::unique_ptr<StartSolve>> starts;
  const int first_axis = options.try_all_axes ? 0 : 2;
  for (int axis = first_axis; axis < 3; ++axis) {
    starts.push_back(std::make_unique<StartSolve>(permuted(base, axis), subset, options));
    if (3 - first_axis > 1) starts.back()->run(1, options.trial_iterations);
  }
  StartSolve* chosen = starts.front().get();
  for (const auto& st : starts)
    if (st->cost() < chosen->cost()) chosen = st.get();
  chosen->run(2, options.max_iterations);
  LocalFit best = chosen->result();
  if (!(best.cost < 1e300)) {
    // Every start diverged: fall back to the principal-axes box, which is still a valid envelope shape.
    best.sq.rotation = base.R0;
    best.sq.center = base.R0 * base.center_local;
    best.sq.scale = base.scale;
    best.sq.eps1 = best.sq.eps2 = options.eps_min;
  }

  return best;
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

namespace {

// The points that may lie outside sq (eps <= 1, so sq is convex): the points are binned into cells
// of a grid in sq's frame, and a cell whose points' bounding box has all 8 corners inside (with a
// 1e-6 safety factor) holds only inside points, by convexity. Large clouds hug the surface of a
// fitted shape in few cells, so most of the exact (pow-heavy) tests are skipped.
std::vector<Eigen::Vector3d> points_not_surely_inside(const Superquadric& sq, const std::vector<Eigen::Vector3d>& points) {
  constexpr size_t kMinPoints = 1000;   // below this the exact test of every point is cheaper
  if (points.size() < kMinPoints || sq.eps1 > 1.0 || sq.eps2 > 1.0) return points;
  // Local coordinates in plain scalars (Eigen's small products stalled on store forwarding here),
  // recomputed in the second pass rather than stored; each point's cell is kept (2 bytes a point).
  // Which cell a point falls in does not change the result, only how many exact tests are skipped:
  // every cell's box is the box of the points binned into it.
  const Eigen::Matrix3d Rt = sq.rotation.transpose();
  const double r00 = Rt(0, 0), r01 = Rt(0, 1), r02 = Rt(0, 2), r10 = Rt(1, 0), r11 = Rt(1, 1), r12 = Rt(1, 2),
               r20 = Rt(2, 0), r21 = Rt(2, 1), r22 = Rt(2, 2);
  const double cx = sq.center.x(), cy = sq.center.y(), cz = sq.center.z();
  auto local = [&](const Eigen::Vector3d& p) {
    const double dx = p.x() - cx, dy = p.y() - cy, dz = p.z() - cz;
    return Eigen::Vector3f(static_cast<float>(r00 * dx + r01 * dy + r02 * dz), static_cast<float>(r10 * dx + r11 * dy + r12 * dz),
                           static_cast<float>(r20 * dx + r21 * dy + r22 * dz));
  };
  float lo0 = 1e30f, lo1 = 1e30f, lo2 = 1e30f, hi0 = -1e30f, hi1 = -1e30f, hi2 = -1e30f;
  for (const auto& p : points) {
    const Eigen::Vector3f q = local(p);
    lo0 = std::min(lo0, q.x()), lo1 = std::min(lo1, q.y()), lo2 = std::min(lo2, q.z());
    hi0 = std::max(hi0, q.x()), hi1 = std::max(hi1, q.y()), hi2 = std::max(hi2, q.z());
  }
  const Eigen::Vector3f lo(lo0, lo1, lo2), hi(hi0, hi1, hi2);
  // About 64 points per cell (each cell costs 8 exact tests), at most 32 cells along an axis.
  const Eigen::Vector3f extent = (hi - lo).cwiseMax(1e-6f);
  const float cell = std::max(std::cbrt(extent.prod() * 64.0f / static_cast<float>(points.size())), extent.maxCoeff() / 32.0f);
  const float inv_cell = 1.0f / cell;
  Eigen::Vector3i dims;
  for (int a = 0; a < 3; ++a) dims(a) = std::clamp(static_cast<int>(std::ceil(extent(a) / cell)), 1, 32);
  struct Box {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = Eigen::Vector3f::Constant(-1e30f);
    bool inside = false;
  };
  std::vector<Box> boxes(static_cast<size_t>(dims.prod()));   // <= 32^3 cells: a 16-bit index
  auto cell_of = [&](const Eigen::Vector3f& q) {
    const int i = std::clamp(static_cast<int>((q.x() - lo0) * inv_cell), 0, dims(0) - 1);
    const int j = std::clamp(static_cast<int>((q.y() - lo1) * inv_cell), 0, dims(1) - 1);
    const int k = std::clamp(static_cast<int>((q.z() - lo2) * inv_cell), 0, dims(2) - 1);
    return static_cast<std::uint16_t>((k * dims(1) + j) * dims(0) + i);
  };
  std::vector<std::uint16_t> cell_index(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f q = local(points[i]);
    const std::uint16_t c = cell_of(q);
    cell_index[i] = c;
    Box& b = boxes[c];
    b.lo = b.lo.cwiseMin(q);
    b.hi = b.hi.cwiseMax(q);
  }
  Superquadric at_origin = sq;
  at_origin.center.setZero();
  at_origin.rotation.setIdentity();
  for (Box& b : boxes) {
    if (b.lo.x() > b.hi.x()) continue;   // empty
    // Float rounding of the local coordinates is covered by padding the box by 1e-6 m.
    const Eigen::Vector3d blo = b.lo.cast<double>().array() - 1e-6, bhi = b.hi.cast<double>().array() + 1e-6;
    b.inside = true;
    for (int corner = 0; corner < 8 && b.inside; ++corner) {
      const Eigen::Vector3d c((corner & 1) ? bhi.x() : blo.x(), (corner & 2) ? bhi.y() : blo.y(), (corner & 4) ? bhi.z() : blo.z());
      b.inside = scale_factor_to_contain(at_origin, c) < 1.0 - 1e-6;
    }
  }
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < points.size(); ++i)
    if (!boxes[cell_index[i]].inside) out.push_back(points[i]);
  return out;
}

}  // namespace

SuperquadricFit fit_superquadric(const std::vector<Eigen::Vector3d>& points, double margin_m,
                                 const SuperquadricFitOptions& options) {
  check_points(points, margin_m);
  const std::vector<Eigen::Vector3d> subset = fit_subset(points, options);
  // Principal axes of every point (O(n), cheap beside the fit): a 200-point subset tilts a box's axes.
  const Start base = principal_start(points, options.scale_min_m);
  SuperquadricFit out;
  LocalFit best;
  if (is_box_shaped(base.scale, options)) {
    // The box of every point along the principal axes: the growth then only has to cover the
    // rounding of the eps_min corners.
    best.sq.rotation = base.R0;
    best.sq.center = base.R0 * base.center_local;
    best.sq.scale = base.scale;
    best.sq.eps1 = best.sq.eps2 = options.eps_min;
    out.box_fit = true;
  } else {
    best = fit_lm(base, subset, options);
  }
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
  // The points outside raw, with the factor f by which raw would have to grow to contain each.
  std::vector<std::pair<double, Eigen::Vector3d>> outside;
  for (const auto& p : points_not_surely_inside(out.raw, points)) {
    const double f = scale_factor_to_contain(out.raw, p);
    // f < 1 - 1e-6 puts p inside raw by far more than the rounding of inside_outside (g = f^(2/eps1)),
    // so the second, pow-heavy test is only needed near the surface.
    if (f >= 1.0 - 1e-9 || (f >= 1.0 - 1e-6 && out.raw.inside_outside(p) > 1.0)) outside.emplace_back(f, p);
    s = std::max(s, f);
  }
  auto all_inside = [&outside](const Superquadric& sq) {
    for (const auto& [f, p] : outside)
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
    std::vector<Eigen::Vector3d> live, still_out;
    live.reserve(outside.size());
    for (const auto& [f, p] : outside) live.push_back(p);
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
