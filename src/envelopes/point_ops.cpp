#include "envelopes/point_ops.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace semsafe::envelopes {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCubeHullInradius = 0.8864518862828913;   // of the 26 normalised cube directions

}  // namespace

void check_points(const PointSet& points, const std::string& where) {
  if (points.size() < 4) throw std::invalid_argument(where + ": need at least 4 points, got " + std::to_string(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) throw std::invalid_argument(where + ": point " + std::to_string(i) + " is not finite");
  }
}

PointSet grow_all_directions(const PointSet& points, double r) {
  if (r <= 0.0) return points;
  PointSet out;
  out.reserve(points.size() * 26);
  const double reach = r / kCubeHullInradius;
  for (const auto& p : points) {
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z) {
          if (x == 0 && y == 0 && z == 0) continue;
          out.push_back(p + reach * Eigen::Vector3d(x, y, z).normalized());
        }
  }
  return out;
}

PointSet grow_horizontally(const PointSet& points, double r) {
  PointSet out = points;
  if (r <= 0.0) return out;
  out.reserve(points.size() * 9);
  const double reach = r / std::cos(kPi / 8);
  for (const auto& p : points) {
    for (int k = 0; k < 8; ++k) out.push_back(p + reach * Eigen::Vector3d(std::cos(k * kPi / 4), std::sin(k * kPi / 4), 0.0));
  }
  return out;
}

PointSet extrude_vertically(const PointSet& points, double dz) {
  PointSet out = points;
  out.reserve(points.size() * 2);
  for (const auto& p : points) out.push_back(p + Eigen::Vector3d(0, 0, dz));
  return out;
}

PointSet sweep_to_workspace(const PointSet& points, const Eigen::Vector3d& d, const Workspace& ws) {
  PointSet out = points;
  out.reserve(points.size() * 2);
  for (const auto& p : points) {
    // Exit parameter of the ray from the box: the smallest t at which a coordinate reaches the
    // face it is heading for.
    double t_exit = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      if (d[i] > 0) t_exit = std::min(t_exit, (ws.max[i] - p[i]) / d[i]);
      else if (d[i] < 0) t_exit = std::min(t_exit, (ws.min[i] - p[i]) / d[i]);
    }
    out.push_back(p + std::max(0.0, t_exit) * d);
  }
  return out;
}

PointSet copy_at_height(const PointSet& points, double z) {
  PointSet out = points;
  out.reserve(points.size() * 2);
  for (const auto& p : points) out.emplace_back(p.x(), p.y(), z);
  return out;
}

Bounds bounds_of(const PointSet& points) {
  Bounds b{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
           Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (const auto& p : points) {
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
  }
  return b;
}

PointSet concatenate(const std::vector<PointSet>& sets) {
  PointSet out;
  for (const auto& s : sets) out.insert(out.end(), s.begin(), s.end());
  return out;
}

PointSet box_corners(const Bounds& b) {
  PointSet out;
  for (int k = 0; k < 8; ++k) {
    out.emplace_back(k & 1 ? b.max.x() : b.min.x(), k & 2 ? b.max.y() : b.min.y(), k & 4 ? b.max.z() : b.min.z());
  }
  return out;
}

}  // namespace semsafe::envelopes
