// Ground-truth geometry of one object part: a box, cylinder, sphere or ellipsoid with a pose.
// Later stages compare their estimates with this truth (coverage, violations).
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace semsafe::sim {

enum class PrimitiveType { kBox, kCylinder, kSphere, kEllipsoid };
std::string_view to_string(PrimitiveType t);
std::optional<PrimitiveType> parse_primitive_type(std::string_view s);

struct Primitive {
  std::string name;                                      // e.g. "screen"
  PrimitiveType type = PrimitiveType::kBox;
  // box/ellipsoid: half-extents; cylinder: (radius, radius, half-height) along local z; sphere: (r, r, r). m
  Eigen::Vector3d size = Eigen::Vector3d::Constant(0.05);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();   // part frame in world (or in a parent frame)
  std::array<float, 4> rgba = {0.7f, 0.7f, 0.7f, 1.0f};

  bool contains(const Eigen::Vector3d& x) const;          // x in the same frame as pose
  // Signed distance approximation: exact for spheres and boxes outside, a bound elsewhere; m.
  double distance(const Eigen::Vector3d& x) const;
  double volume() const;                                  // m^3
  // Deterministic surface samples with roughly spacing_m between neighbours (at least a few per face).
  std::vector<Eigen::Vector3d> sample_surface(double spacing_m) const;
  // Axis-aligned bounding box corners in the pose's frame.
  void bounding_box(Eigen::Vector3d& lo, Eigen::Vector3d& hi) const;
};

}  // namespace semsafe::sim
