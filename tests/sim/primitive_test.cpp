// Ground-truth primitives: surface samples lie on the surface, volumes and containment agree.
#include <gtest/gtest.h>

#include <random>

#include "sim/primitive.h"

namespace semsafe::sim {
namespace {

Primitive make(PrimitiveType t, Eigen::Vector3d size) {
  Primitive p;
  p.type = t;
  p.size = size;
  p.pose = Eigen::Translation3d(0.3, -0.1, 0.2) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  return p;
}

const std::vector<Primitive>& catalogue() {
  static const std::vector<Primitive> c = {
      make(PrimitiveType::kBox, {0.1, 0.05, 0.02}), make(PrimitiveType::kCylinder, {0.04, 0.04, 0.1}),
      make(PrimitiveType::kSphere, {0.07, 0.07, 0.07}), make(PrimitiveType::kEllipsoid, {0.1, 0.06, 0.03})};
  return c;
}

TEST(Primitive, SurfaceSamplesLieOnTheSurface) {
  for (const auto& p : catalogue()) {
    const auto pts = p.sample_surface(0.01);
    ASSERT_GT(pts.size(), 20u) << to_string(p.type);
    for (const auto& x : pts) EXPECT_NEAR(p.distance(x), 0.0, 1e-9) << to_string(p.type);
  }
}

TEST(Primitive, MonteCarloVolumeAgreesWithClosedForm) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const auto& p : catalogue()) {
    const double r = p.size.norm();
    int inside = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) inside += p.contains(p.pose * Eigen::Vector3d(u(rng) * r, u(rng) * r, u(rng) * r));
    EXPECT_NEAR(inside / double(n) * 8 * r * r * r, p.volume(), 0.03 * p.volume()) << to_string(p.type);
  }
}

TEST(Primitive, ContainsAgreesWithTheSignOfDistance) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (const auto& p : catalogue())
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d x = p.pose.translation() + Eigen::Vector3d(u(rng), u(rng), u(rng));
      EXPECT_EQ(p.contains(x), p.distance(x) <= 0.0) << to_string(p.type);
    }
}

TEST(Primitive, DistanceLowerBoundNeverExceedsTheDistance) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (const auto& p : catalogue())
    for (int i = 0; i < 5000; ++i) {
      const Eigen::Vector3d x = p.pose.translation() + Eigen::Vector3d(u(rng), u(rng), u(rng));
      EXPECT_LE(p.distance_lower_bound(x), p.distance(x) + 1e-12) << to_string(p.type);
    }
}

TEST(Primitive, DistanceLowerBoundIsCloseToTheDistanceFarAway) {
  for (const auto& p : catalogue()) {   // a bound that culls nothing would be useless
    const Eigen::Vector3d far = p.pose.translation() + Eigen::Vector3d(3, 0, 0);
    EXPECT_GT(p.distance_lower_bound(far), 0.25 * p.distance(far)) << to_string(p.type);
  }
}

TEST(Primitive, BoundingBoxEnclosesTheSurface) {
  for (const auto& p : catalogue()) {
    Eigen::Vector3d lo, hi;
    p.bounding_box(lo, hi);
    for (const auto& x : p.sample_surface(0.01))
      EXPECT_TRUE(((x - lo).array() >= -1e-12).all() && ((hi - x).array() >= -1e-12).all());
  }
}

}  // namespace
}  // namespace semsafe::sim
