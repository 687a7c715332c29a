#include "perception/part_split.h"

#include "perception/point_cloud.h"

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

bool try_split(const PointList& pts, const PartSplitOptions& o, std::uint64_t seed, std::vector<PointList>& out) {
  bool found = false;
  const Plane plane = fit_plane_ransac(pts, o.plane_threshold_m, o.ransac_iterations, seed, found);
  if (!found) return false;
  // The slab around the dominant plane is one part (a keyboard with its edges, a table top);
  // what is left falls apart into connected pieces (the screen, the table legs).
  PointList slab, rest;
  for (const auto& p : pts) (std::abs(plane.distance(p)) <= o.slab_m ? slab : rest).push_back(p);
  const size_t min_points =
      std::max<size_t>(static_cast<size_t>(o.min_part_points), static_cast<size_t>(o.min_part_fraction * pts.size()));
  if (slab.size() < min_points || rest.size() < static_cast<size_t>(o.min_part_points)) return false;
  std::vector<PointList> pieces = connected_components(rest, o.connect_radius_m);
  std::vector<PointList> parts = {slab}, crumbs;
  for (auto& piece : pieces)
    (piece.size() >= static_cast<size_t>(o.min_part_points) ? parts : crumbs).push_back(std::move(piece));
  if (parts.size() < 2 || static_cast<int>(parts.size()) > o.max_parts) return false;
  // Crumbs stay enclosed, with the part whose bounding box is nearest to them.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;
  for (const auto& part : parts) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
    for (const auto& p : part) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    boxes.emplace_back(lo, hi);
  }
  for (const auto& crumb : crumbs) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : crumb) c += p;
    c /= static_cast<double>(crumb.size());
    size_t best = 0;
    double best_d = 1e300;
    for (size_t i = 0; i < boxes.size(); ++i) {
      const double d = (c - c.cwiseMax(boxes[i].first).cwiseMin(boxes[i].second)).norm();
      if (d < best_d) best_d = d, best = i;
    }
    parts[best].insert(parts[best].end(), crumb.begin(), crumb.end());
  }
  const double whole = principal_box_volume(pts);
  double sum = 0.0;
  for (const auto& part : parts) sum += principal_box_volume(part);
  if (!(whole > 0.0) || sum > o.max_volume_ratio * whole) return false;
  out = std::move(parts);
  return true;
}

void split_recursive(const PointList& pts, const PartSplitOptions& o, std::uint64_t seed, std::vector<PointList>& out,
                     int depth) {
  std::vector<PointList> parts;
  if (depth < o.max_depth && try_split(pts, o, seed, parts)) {
    for (size_t i = 0; i < parts.size(); ++i) split_recursive(parts[i], o, seed * 31 + i + 1, out, depth + 1);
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
  // Hypotheses are scored on at most 2000 sampled points: the inlier share is what matters.
  PointList scored;
  if (points.size() <= 2000) {
    scored = points;
  } else {
    for (int i = 0; i < 2000; ++i) scored.push_back(points[pick(rng)]);
  }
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
    for (const auto& p : scored) count += std::abs(cand.distance(p)) <= threshold_m ? 1 : 0;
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

std::vector<PointList> connected_components(const PointList& points, double radius_m) {
  // Cells of size radius; occupied cells that touch (26-neighbourhood) are connected.
  VoxelGrid cells(static_cast<float>(radius_m));
  std::vector<std::int32_t> cell_of(points.size());
  for (size_t i = 0; i < points.size(); ++i) cell_of[i] = cells.insert_key_of(points[i].cast<float>());
  std::vector<std::int32_t> parent(cells.size());
  for (size_t c = 0; c < parent.size(); ++c) parent[c] = static_cast<std::int32_t>(c);
  auto root = [&parent](std::int32_t c) {
    while (parent[static_cast<size_t>(c)] != c) c = parent[static_cast<size_t>(c)] = parent[static_cast<size_t>(parent[static_cast<size_t>(c)])];
    return c;
  };
  std::vector<std::int32_t> neighbours;
  for (size_t i = 0; i < points.size(); ++i) {
    cells.neighbour_cells(points[i].cast<float>(), neighbours);
    for (std::int32_t n : neighbours) {
      const std::int32_t a = root(cell_of[i]), b = root(n);
      if (a != b) parent[static_cast<size_t>(a)] = b;
    }
  }
  std::vector<std::int32_t> component(cells.size(), -1);
  std::vector<PointList> out;
  for (size_t i = 0; i < points.size(); ++i) {
    const std::int32_t r = root(cell_of[i]);
    if (component[static_cast<size_t>(r)] < 0) {
      component[static_cast<size_t>(r)] = static_cast<std::int32_t>(out.size());
      out.emplace_back();
    }
    out[static_cast<size_t>(component[static_cast<size_t>(r)])].push_back(points[i]);
  }
  return out;
}

std::vector<PointList> split_into_parts(const PointList& points, const PartSplitOptions& options) {
  std::vector<PointList> parts;
  split_recursive(points, options, options.seed, parts, 0);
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
