#include "sim/primitive.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace semsafe::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;

int steps_for(double length, double spacing) {
  return std::max(2, static_cast<int>(std::ceil(length / spacing)) + 1);
}
}  // namespace

std::string_view to_string(PrimitiveType t) {
  switch (t) {
    case PrimitiveType::kBox: return "box";
    case PrimitiveType::kCylinder: return "cylinder";
    case PrimitiveType::kSphere: return "sphere";
    case PrimitiveType::kEllipsoid: return "ellipsoid";
  }
  return "box";
}

std::optional<PrimitiveType> parse_primitive_type(std::string_view s) {
  if (s == "box") return PrimitiveType::kBox;
  if (s == "cylinder") return PrimitiveType::kCylinder;
  if (s == "sphere") return PrimitiveType::kSphere;
  if (s == "ellipsoid") return PrimitiveType::kEllipsoid;
  return std::nullopt;
}

bool Primitive::contains(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d p = pose.inverse() * x;
  switch (type) {
    case PrimitiveType::kBox:
      return (p.cwiseAbs() - size).maxCoeff() <= 0.0;
    case PrimitiveType::kCylinder:
      return p.head<2>().norm() <= size.x() && std::abs(p.z()) <= size.z();
    case PrimitiveType::kSphere:
      return p.norm() <= size.x();
    case PrimitiveType::kEllipsoid:
      return p.cwiseQuotient(size).squaredNorm() <= 1.0;
  }
  return false;
}

double Primitive::distance(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d p = pose.inverse() * x;
  switch (type) {
    case PrimitiveType::kBox: {
      const Eigen::Vector3d q = p.cwiseAbs() - size;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case PrimitiveType::kCylinder: {
      const Eigen::Vector2d q(p.head<2>().norm() - size.x(), std::abs(p.z()) - size.z());
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case PrimitiveType::kSphere:
      return p.norm() - size.x();
    case PrimitiveType::kEllipsoid: {
      // Scaled-sphere bound: exact on the surface's sign, conservative in magnitude.
      const double k = p.cwiseQuotient(size).norm();
      return (k - 1.0) * size.minCoeff();
    }
  }
  return 0.0;
}

double Primitive::distance_lower_bound(const Eigen::Vector3d& x) const {
  const double d = (x - pose.translation()).norm();
  switch (type) {
    case PrimitiveType::kBox: return d - size.norm();   // the circumradius: every boundary point is within it
    case PrimitiveType::kCylinder: return d - std::hypot(size.x(), size.z());
    case PrimitiveType::kSphere: return d - size.x();
    case PrimitiveType::kEllipsoid: return (d / size.maxCoeff() - 1.0) * size.minCoeff();   // as distance()'s k >= d / a_max
  }
  return -std::numeric_limits<double>::infinity();
}

double Primitive::volume() const {
  switch (type) {
    case PrimitiveType::kBox: return 8.0 * size.prod();
    case PrimitiveType::kCylinder: return kPi * size.x() * size.x() * 2.0 * size.z();
    case PrimitiveType::kSphere: return 4.0 / 3.0 * kPi * std::pow(size.x(), 3);
    case PrimitiveType::kEllipsoid: return 4.0 / 3.0 * kPi * size.prod();
  }
  return 0.0;
}

std::vector<Eigen::Vector3d> Primitive::sample_surface(double spacing) const {
  std::vector<Eigen::Vector3d> local;
  if (type == PrimitiveType::kBox) {
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int nu = steps_for(2 * size[u], spacing), nv = steps_for(2 * size[v], spacing);
      for (double sign : {-1.0, 1.0})
        for (int i = 0; i < nu; ++i)
          for (int j = 0; j < nv; ++j) {
            Eigen::Vector3d p;
            p[axis] = sign * size[axis];
            p[u] = -size[u] + 2 * size[u] * i / (nu - 1);
            p[v] = -size[v] + 2 * size[v] * j / (nv - 1);
            local.push_back(p);
          }
    }
  } else if (type == PrimitiveType::kCylinder) {
    const double r = size.x(), hz = size.z();
    const int na = steps_for(2 * kPi * r, spacing), nz = steps_for(2 * hz, spacing);
    for (int i = 0; i < na; ++i) {
      const double a = 2 * kPi * i / na;
      for (int j = 0; j < nz; ++j) local.emplace_back(r * std::cos(a), r * std::sin(a), -hz + 2 * hz * j / (nz - 1));
    }
    const int nr = steps_for(r, spacing);
    for (double sign : {-1.0, 1.0})
      for (int k = 0; k < nr; ++k) {
        const double rr = r * k / (nr - 1);
        const int n = std::max(1, static_cast<int>(std::ceil(2 * kPi * rr / spacing)));
        for (int i = 0; i < n; ++i) {
          const double a = 2 * kPi * i / n;
          local.emplace_back(rr * std::cos(a), rr * std::sin(a), sign * hz);
        }
      }
  } else {
    // Sphere and ellipsoid: latitude-longitude grid on the unit sphere, scaled.
    const double rmax = size.maxCoeff();
    const int nlat = steps_for(kPi * rmax, spacing);
    for (int i = 0; i < nlat; ++i) {
      const double th = kPi * i / (nlat - 1);
      const int nlon = std::max(1, static_cast<int>(std::ceil(2 * kPi * rmax * std::sin(th) / spacing)));
      for (int j = 0; j < nlon; ++j) {
        const double ph = 2 * kPi * j / nlon;
        local.emplace_back(size.x() * std::sin(th) * std::cos(ph), size.y() * std::sin(th) * std::sin(ph),
                           size.z() * std::cos(th));
      }
    }
  }
  for (auto& p : local) p = pose * p;
  return local;
}

void Primitive::bounding_box(Eigen::Vector3d& lo, Eigen::Vector3d& hi) const {
  // |R| * half-extent gives the world-axis half-extent of any of these convex shapes' boxes.
  const Eigen::Vector3d half = pose.linear().cwiseAbs() * size;
  lo = pose.translation() - half;
  hi = pose.translation() + half;
}

}  // namespace semsafe::sim
