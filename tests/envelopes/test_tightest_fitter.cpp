// TightestFitter: the smallest of several conservative envelopes, still enclosing every point.
#include "envelopes/tightest_fitter.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "envelope_test_util.h"
#include "envelopes/bounding_fitter.h"

namespace semsafe::envelopes {
namespace {

using testing::box_surface;

// A conservative but loose candidate: the bounding fit with every half-extent doubled.
class DoubledBoxFitter final : public EnvelopeFitter {
 public:
  geometry::Superquadric fit(const PointSet& points, double margin_m) const override {
    geometry::Superquadric s = BoundingSuperquadricFitter().fit(points, margin_m);
    s.scale *= 2.0;
    return s;
  }
};

// A candidate that cannot fit anything (as a least-squares fit that fails).
class FailingFitter final : public EnvelopeFitter {
 public:
  geometry::Superquadric fit(const PointSet&, double) const override {
    throw std::invalid_argument("failing fitter: no fit");
  }
};

std::vector<std::unique_ptr<EnvelopeFitter>> fitters(std::unique_ptr<EnvelopeFitter> a,
                                                     std::unique_ptr<EnvelopeFitter> b) {
  std::vector<std::unique_ptr<EnvelopeFitter>> v;
  v.push_back(std::move(a));
  v.push_back(std::move(b));
  return v;
}

TEST(TightestFitter, KeepsTheSmallerOfTwoEnclosingCandidatesInEitherOrder) {
  const PointSet box = box_surface({0.4, 0.1, 0.2}, {0.1, 0.05, 0.2});
  const double tight = BoundingSuperquadricFitter().fit(box, 0.01).volume();
  const TightestFitter ab(fitters(std::make_unique<DoubledBoxFitter>(), std::make_unique<BoundingSuperquadricFitter>()));
  const TightestFitter ba(fitters(std::make_unique<BoundingSuperquadricFitter>(), std::make_unique<DoubledBoxFitter>()));
  EXPECT_DOUBLE_EQ(ab.fit(box, 0.01).volume(), tight);
  EXPECT_DOUBLE_EQ(ba.fit(box, 0.01).volume(), tight);
}

TEST(TightestFitter, EveryPointStaysInsideOnRandomRotatedBoxes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> half(0.02, 0.3), angle(-3.0, 3.0);
  const TightestFitter fitter(fitters(std::make_unique<DoubledBoxFitter>(), std::make_unique<BoundingSuperquadricFitter>()));
  for (int k = 0; k < 10; ++k) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(angle(rng), Eigen::Vector3d(angle(rng), angle(rng), angle(rng)).normalized()).toRotationMatrix();
    const PointSet pts = box_surface({0.5, 0.0, 0.3}, {half(rng), half(rng), half(rng)}, 0.02, R);
    const auto s = fitter.fit(pts, 0.01);
    for (const auto& p : pts) ASSERT_LE(s.inside_outside(p), 1.0 + 1e-9);
  }
}

TEST(TightestFitter, ACandidateThatFailsIsSkipped) {
  const PointSet box = box_surface({0, 0, 0}, {0.1, 0.1, 0.1});
  const TightestFitter fitter(fitters(std::make_unique<FailingFitter>(), std::make_unique<BoundingSuperquadricFitter>()));
  EXPECT_DOUBLE_EQ(fitter.fit(box, 0.0).volume(), BoundingSuperquadricFitter().fit(box, 0.0).volume());
}

TEST(TightestFitter, WhenEveryCandidateFailsTheErrorComesThrough) {
  const TightestFitter fitter(fitters(std::make_unique<FailingFitter>(), std::make_unique<FailingFitter>()));
  EXPECT_THROW(fitter.fit(box_surface({0, 0, 0}, {0.1, 0.1, 0.1}), 0.0), std::invalid_argument);
}

TEST(TightestFitter, NeedsAtLeastOneCandidate) {
  EXPECT_THROW(TightestFitter({}), std::invalid_argument);
}

}  // namespace
}  // namespace semsafe::envelopes
