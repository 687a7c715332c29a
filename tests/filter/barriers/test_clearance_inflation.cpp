// inflate_for_clearance: the grown superquadric holds the whole Minkowski sum with the ball.
#include "filter/barriers/clearance_inflation.h"

#include <gtest/gtest.h>

#include <random>

namespace semsafe::filter {
namespace {

constexpr double kPi = 3.14159265358979323846;

double signed_pow(double c, double e) { return (c < 0 ? -1.0 : 1.0) * std::pow(std::fabs(c), e); }

// Largest g of the grown shape over random points at distance r along the outward normal.
double worst_offset_value(const geometry::Superquadric& s, const geometry::Superquadric& grown, double r, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> eta(-kPi / 2, kPi / 2), omega(-kPi, kPi);
  double worst = 0.0;
  Eigen::Vector3d grad;
  for (int k = 0; k < 5000; ++k) {
    const double e = eta(rng), w = omega(rng);
    const Eigen::Vector3d local(s.scale.x() * signed_pow(std::cos(e), s.eps1) * signed_pow(std::cos(w), s.eps2),
                                s.scale.y() * signed_pow(std::cos(e), s.eps1) * signed_pow(std::sin(w), s.eps2),
                                s.scale.z() * signed_pow(std::sin(e), s.eps1));
    const Eigen::Vector3d p = s.center + s.rotation * local;
    s.inside_outside(p, grad);
    if (grad.norm() == 0.0) continue;
    worst = std::max(worst, grown.inside_outside(p + r * grad.normalized()));
  }
  return worst;
}

TEST(ClearanceInflation, ElongatedEllipsoidNeedsMoreThanPlainInflation) {
  geometry::Superquadric s;
  s.scale = Eigen::Vector3d(0.3, 0.01, 0.2);
  std::mt19937_64 rng(1);
  EXPECT_GT(worst_offset_value(s, s.inflated(0.05), 0.05, rng), 1.05);   // the bulge of the offset surface
  const geometry::Superquadric grown = inflate_for_clearance(s, 0.05);
  EXPECT_LE(worst_offset_value(s, grown, 0.05, rng), 1.0);
}

TEST(ClearanceInflation, GrownShapeHoldsTheOffsetSurfaceForVariedShapes) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> scale(0.01, 0.6), eps(0.2, 1.5), angle(-kPi, kPi);
  for (int k = 0; k < 30; ++k) {
    geometry::Superquadric s;
    s.scale = Eigen::Vector3d(scale(rng), scale(rng), scale(rng));
    s.eps1 = eps(rng);
    s.eps2 = eps(rng);
    s.rotation = Eigen::AngleAxisd(angle(rng), Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    s.center = Eigen::Vector3d(0.5, -0.2, 0.1);
    for (double r : {0.011, 0.06}) {
      EXPECT_LE(worst_offset_value(s, inflate_for_clearance(s, r), r, rng), 1.0) << "shape " << k << " r " << r;
    }
  }
}

TEST(ClearanceInflation, SphereGrowsByAboutTheRadius) {
  geometry::Superquadric s;
  s.scale = Eigen::Vector3d::Constant(0.1);
  const geometry::Superquadric grown = inflate_for_clearance(s, 0.05);
  EXPECT_NEAR(grown.scale.x(), 0.15, 0.002);
  EXPECT_GE(grown.scale.x(), 0.15);
}

TEST(ClearanceInflation, ContainsThePlainInflation) {
  geometry::Superquadric s;
  s.scale = Eigen::Vector3d(0.2, 0.05, 0.1);
  s.eps1 = 0.25;
  s.eps2 = 0.25;
  const geometry::Superquadric grown = inflate_for_clearance(s, 0.03);
  EXPECT_TRUE((grown.scale.array() >= s.inflated(0.03).scale.array()).all());
}

TEST(ClearanceInflation, ZeroRadiusLeavesTheShape) {
  geometry::Superquadric s;
  s.scale = Eigen::Vector3d(0.2, 0.05, 0.1);
  EXPECT_EQ(inflate_for_clearance(s, 0.0).scale, s.scale);
}

TEST(ClearanceInflation, OneInflatorServesEveryRadiusAsTheSingleCallWould) {
  geometry::Superquadric s;
  s.scale = Eigen::Vector3d(0.25, 0.04, 0.12);
  s.eps1 = 0.4;
  s.eps2 = 1.6;
  s.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const ClearanceInflator inflator(s);
  for (double r : {0.0, 0.02, 0.045, 0.06, 0.09}) {
    const geometry::Superquadric a = inflator.inflate(r), b = inflate_for_clearance(s, r);
    EXPECT_EQ(a.scale, b.scale) << "r " << r;
    EXPECT_EQ(a.center, b.center) << "r " << r;
  }
}

TEST(ClearanceInflation, GrowthIsMonotonicInTheRadius) {
  geometry::Superquadric s;
  s.scale = Eigen::Vector3d(0.3, 0.01, 0.2);
  const ClearanceInflator inflator(s);
  Eigen::Vector3d previous = s.scale;
  for (double r = 0.01; r < 0.1; r += 0.01) {
    const Eigen::Vector3d scale = inflator.inflate(r).scale;
    EXPECT_TRUE((scale.array() > previous.array()).all()) << "r " << r;
    previous = scale;
  }
}

}  // namespace
}  // namespace semsafe::filter
