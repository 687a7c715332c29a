// BoundingSuperquadricFitter: conservative enclosure of a point set with a margin.
#include "envelopes/bounding_fitter.h"

#include <gtest/gtest.h>

#include <random>

#include "envelope_test_util.h"

namespace semsafe::envelopes {
namespace {

using testing::box_surface;

// Largest g over points displaced by the margin in random directions (the margin ball).
double worst_over_margin_balls(const geometry::Superquadric& s, const PointSet& points, double margin, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  double worst = 0.0;
  for (const auto& p : points) {
    for (int k = 0; k < 8; ++k) worst = std::max(worst, s.inside_outside(p + margin * Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized()));
  }
  return worst;
}

TEST(BoundingSuperquadricFitter, EnclosesEveryPointWithItsMarginBall) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> half(0.01, 0.4), angle(-3.0, 3.0);
  const BoundingSuperquadricFitter fitter;
  for (int k = 0; k < 20; ++k) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle(rng), Eigen::Vector3d(angle(rng), angle(rng), angle(rng)).normalized()).toRotationMatrix();
    const PointSet points = box_surface(Eigen::Vector3d(0.4, -0.1, 0.2), Eigen::Vector3d(half(rng), half(rng), half(rng)), 0.03, R);
    for (double margin : {0.0, 0.02}) {
      const geometry::Superquadric s = fitter.fit(points, margin);
      EXPECT_TRUE(s.valid());
      EXPECT_LE(worst_over_margin_balls(s, points, margin, rng), 1.0) << "box " << k << " margin " << margin;
    }
  }
}

TEST(BoundingSuperquadricFitter, UsesBoxLikeExponents) {
  const geometry::Superquadric s = BoundingSuperquadricFitter().fit(box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.2, 0.05)), 0.0);
  EXPECT_EQ(s.eps1, 0.25);
  EXPECT_EQ(s.eps2, 0.25);
}

TEST(BoundingSuperquadricFitter, IsNotFarLargerThanTheBoxItEncloses) {
  const Eigen::Vector3d half(0.16, 0.11, 0.009);
  const geometry::Superquadric s = BoundingSuperquadricFitter().fit(box_surface(Eigen::Vector3d(0.5, 0.2, 0.01), half, 0.01), 0.01);
  const double grown_box = 8 * (half.array() + 0.01).prod();
  EXPECT_LT(s.volume(), 1.6 * grown_box);
  EXPECT_GT(s.volume(), grown_box * 0.9);
}

TEST(BoundingSuperquadricFitter, BestFrameFollowsARotatedObject) {
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const PointSet points = box_surface(Eigen::Vector3d(0.5, 0, 0.1), Eigen::Vector3d(0.3, 0.05, 0.05), 0.02, yaw);
  const geometry::Superquadric best = BoundingSuperquadricFitter().fit(points, 0.0);
  BoundingFitSettings aligned;
  aligned.frame = FitFrame::kAxisAligned;
  const geometry::Superquadric axis = BoundingSuperquadricFitter(aligned).fit(points, 0.0);
  EXPECT_TRUE(axis.rotation.isIdentity());
  EXPECT_LT(best.volume(), 0.5 * axis.volume());
}

TEST(BoundingSuperquadricFitter, FlatPointSetGivesASolid) {
  PointSet flat;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) flat.emplace_back(0.01 * i, 0.02 * j, 0.3);
  const geometry::Superquadric s = BoundingSuperquadricFitter().fit(flat, 0.0);
  EXPECT_TRUE(s.valid());
  EXPECT_GE(s.scale.minCoeff(), 0.005);
  for (const auto& p : flat) EXPECT_LE(s.inside_outside(p), 1.0);
}

TEST(BoundingSuperquadricFitter, RejectsTooFewPointsAndNonFiniteCoordinates) {
  const BoundingSuperquadricFitter fitter;
  EXPECT_THROW(fitter.fit({Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), Eigen::Vector3d::UnitX()}, 0.0), std::invalid_argument);
  PointSet bad = box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.1));
  bad[3].x() = NAN;
  try {
    fitter.fit(bad, 0.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("point 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fitter.fit(box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.1)), -0.1), std::invalid_argument);
}

}  // namespace
}  // namespace semsafe::envelopes
