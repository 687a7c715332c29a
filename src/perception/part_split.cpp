#include "perception/part_split.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace semsafe::perception {
namespace {

Plane plane_through(const PointList& pts, const std::vector<size_t>& idx) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i : idx) mean += pts[i];
  mean /= static_cast<double>(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t i : idx) cov += (pts[i] - mean) * (pts[i] - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Plane p;
  p.normal = eig.eigenvectors().col(0);   // smallest eigenvalue
  p.offset = -p.normal.dot(mean);
  return p;
}

std::vector<size_t> inliers_of(const PointList& pts, const Plane& plane, double threshold) {
  std::vector<size_t> in;
  for (size_t i = 0; i < pts.size(); ++i)
    if (std::abs(plane.distance(pts[i])) <= threshold) in.push_back(i);
  return in;
}

struct Split {
  PointList a, b;
};

bool try_split(const PointList& pts, const PartSplitOptions& o, std::uint64_t seed, Split& out) {
  bool found = false;
  const Plane pa = fit_plane_ransac(pts, o.plane_threshold_m, o.ransac_iterations, seed, found);
  if (!found) return false;
  PointList rest;
  for (const auto& p : pts)
    if (std::abs(pa.distance(p)) > o.plane_threshold_m) rest.push_back(p);
  const size_t min_points =
      std::max<size_t>(static_cast<size_t>(o.min_part_points), static_cast<size_t>(o.min_part_fraction * pts.size()));
  const double cos_max = std::cos(o.min_plane_angle_deg * M_PI / 180.0);
  // The second plane must cross the first; parallel ones (the back face of a board) are skipped.
  Plane pb;
  bool crossing = false;
  for (int attempt = 0; attempt < 3 && rest.size() >= min_points && !crossing; ++attempt) {
    pb = fit_plane_ransac(rest, o.plane_threshold_m, o.ransac_iterations, seed + 101 * (attempt + 1), found);
    if (!found) return false;
    if (std::abs(pa.normal.dot(pb.normal)) <= cos_max) {
      crossing = true;
      break;
    }
    PointList keep;
    for (const auto& p : rest)
      if (std::abs(pb.distance(p)) > o.plane_threshold_m) keep.push_back(p);
    rest.swap(keep);
  }
  if (!crossing) return false;
  Split s;
  for (const auto& p : pts) (std::abs(pa.distance(p)) <= std::abs(pb.distance(p)) ? s.a : s.b).push_back(p);
  if (s.a.size() < min_points || s.b.size() < min_points) return false;
  const double whole = principal_box_volume(pts);
  const double parts = principal_box_volume(s.a) + principal_box_volume(s.b);
  if (!(whole > 0.0) || parts > o.max_volume_ratio * whole) return false;
  out = std::move(s);
  return true;
}

void split_recursive(const PointList& pts, const PartSplitOptions& o, std::uint64_t seed, std::vector<PointList>& out,
                     int& budget) {
  Split s;
  if (budget > 1 && try_split(pts, o, seed, s)) {
    --budget;   // one part became two
    split_recursive(s.a, o, seed * 31 + 1, out, budget);
    split_recursive(s.b, o, seed * 31 + 2, out, budget);
    return;
  }
  out.push_back(pts);
}

}  // namespace

Plane fit_plane_ransac(const PointList& points, double threshold_m, int iterations, std::uint64_t seed, bool& found) {
  found = false;
  Plane best;
  if (points.size() < 3) return best;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, points.size() - 1);
  size_t best_count = 0;
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Vector3d& p0 = points[pick(rng)];
    const Eigen::Vector3d& p1 = points[pick(rng)];
    const Eigen::Vector3d& p2 = points[pick(rng)];
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
    if (n.norm() < 1e-9) continue;
    Plane cand;
    cand.normal = n.normalized();
    cand.offset = -cand.normal.dot(p0);
    size_t count = 0;
    for (const auto& p : points) count += std::abs(cand.distance(p)) <= threshold_m ? 1 : 0;
    if (count > best_count) best_count = count, best = cand;
  }
  if (best_count < 3) return best;
  const auto in = inliers_of(points, best, threshold_m);
  found = true;
  return plane_through(points, in);
}

double principal_box_volume(const PointList& points) {
  if (points.size() < 2) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::Matrix3d R = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& p : points) {
    const Eigen::Vector3d q = R.transpose() * (p - mean);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return (hi - lo).prod();
}

std::vector<PointList> split_into_parts(const PointList& points, const PartSplitOptions& options) {
  std::vector<PointList> parts;
  int budget = std::max(1, options.max_parts);
  split_recursive(points, options, options.seed, parts, budget);
  return parts;
}

ObjectEnvelope fit_object_envelope(const PointList& points, double margin_m, const PartSplitOptions& split,
                                   const SuperquadricFitOptions& fit) {
  if (points.size() < 4)
    throw std::invalid_argument("object envelope: needs at least 4 points, got " + std::to_string(points.size()));
  ObjectEnvelope env;
  for (const PointList& part : split_into_parts(points, split)) {
    SuperquadricFit f = fit_superquadric(part, margin_m, fit);
    env.max_growth_factor = std::max(env.max_growth_factor, f.growth_factor);
    env.max_growth_m = std::max(env.max_growth_m, f.max_growth_m);
    env.parts.push_back(f.envelope);
    env.fits.push_back(std::move(f));
  }
  return env;
}

}  // namespace semsafe::perception
