// Specification of the Ceres superquadric fitter: it recovers known shapes from noisy surface
// samples and always returns an envelope that encloses every input point.
#include <gtest/gtest.h>

#include <random>

#include "perception/superquadric_fit.h"
#include "perception/superquadric_residual.h"
#include "synthetic.h"

namespace semsafe::perception {
namespace {

using testing::Points;

// |cos| of the angle between a direction and the closest superquadric body axis.
double best_axis_alignment(const geometry::Superquadric& sq, const Eigen::Vector3d& dir) {
  return (sq.rotation.transpose() * dir.normalized()).cwiseAbs().maxCoeff();
}

// Half-extent of the fit along a world direction (the body axis most aligned with it).
double extent_along(const geometry::Superquadric& sq, const Eigen::Vector3d& dir) {
  Eigen::Index i;
  (sq.rotation.transpose() * dir.normalized()).cwiseAbs().maxCoeff(&i);
  return sq.scale(i);
}

TEST(SuperquadricFit, RecoversRotatedBoxWithinFiveMillimetres) {
  std::mt19937_64 rng(1);
  const Eigen::Vector3d half(0.10, 0.06, 0.03);
  const auto pose = testing::make_pose({0.4, -0.1, 0.2}, Eigen::Vector3d(0.3, -0.2, 1.0), 0.7);
  Points pts = testing::sample_box(half, pose, 0.01);
  testing::add_noise(pts, 0.001, rng);
  const SuperquadricFit fit = fit_superquadric(pts, 0.0);
  EXPECT_LT((fit.raw.center - pose.translation()).norm(), 0.005);
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d axis = pose.linear().col(a);
    EXPECT_GT(best_axis_alignment(fit.raw, axis), 0.99) << "axis " << a;
    EXPECT_NEAR(extent_along(fit.raw, axis), half(a), 0.005) << "axis " << a;
  }
  EXPECT_LT(fit.raw.eps1, 0.3);
  EXPECT_LT(fit.raw.eps2, 0.3);
}

TEST(SuperquadricFit, RecoversEllipsoidWithExponentsNearOne) {
  std::mt19937_64 rng(2);
  const Eigen::Vector3d half(0.08, 0.05, 0.035);
  const auto pose = testing::make_pose({-0.2, 0.3, 0.1}, Eigen::Vector3d(1.0, 1.0, 0.0), 0.5);
  Points pts = testing::sample_ellipsoid(half, pose, 600, rng);
  testing::add_noise(pts, 0.001, rng);
  const SuperquadricFit fit = fit_superquadric(pts, 0.0);
  EXPECT_LT((fit.raw.center - pose.translation()).norm(), 0.004);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(extent_along(fit.raw, pose.linear().col(a)), half(a), 0.004) << "axis " << a;
  EXPECT_GT(fit.raw.eps1, 0.8);
  EXPECT_GT(fit.raw.eps2, 0.8);
}

TEST(SuperquadricFit, RecoversCylinderWithAxisAlongBodyZ) {
  std::mt19937_64 rng(3);
  const double radius = 0.045, half_height = 0.12;
  const auto pose = testing::make_pose({0.1, 0.1, 0.3}, Eigen::Vector3d(1.0, 0.0, 0.2), 0.4);
  Points pts = testing::sample_cylinder(radius, half_height, pose, 0.008);
  testing::add_noise(pts, 0.001, rng);
  const SuperquadricFit fit = fit_superquadric(pts, 0.0);
  const Eigen::Vector3d axis = pose.linear().col(2);
  EXPECT_GT(std::abs(fit.raw.rotation.col(2).dot(axis)), 0.99);   // eps1 governs the flat caps
  EXPECT_NEAR(fit.raw.scale.z(), half_height, 0.006);
  EXPECT_NEAR(fit.raw.scale.x(), radius, 0.005);
  EXPECT_NEAR(fit.raw.scale.y(), radius, 0.005);
  EXPECT_LT(fit.raw.eps1, 0.3);   // flat caps
  EXPECT_GT(fit.raw.eps2, 0.8);   // round cross-section
  EXPECT_LT((fit.raw.center - pose.translation()).norm(), 0.005);
}

TEST(SuperquadricFit, EnvelopeEnclosesEveryPointIncludingOutliers) {
  std::mt19937_64 rng(4);
  Points pts = testing::sample_box({0.05, 0.05, 0.02}, testing::make_pose({0, 0, 0}), 0.01);
  testing::add_noise(pts, 0.003, rng);
  pts.push_back({0.12, 0.0, 0.0});   // an outlier the robust loss ignores but the envelope must not
  const double margin = 0.02;
  const SuperquadricFit fit = fit_superquadric(pts, margin);
  for (const auto& p : pts) {
    EXPECT_LE(fit.enclosing.inside_outside(p), 1.0);
    EXPECT_LE(fit.envelope.inside_outside(p), 1.0);
  }
  EXPECT_TRUE((fit.envelope.scale - fit.enclosing.scale).isApproxToConstant(margin, 1e-12));
  EXPECT_GT(fit.growth_factor, 1.5);   // the outlier forced the growth, and it is reported
  EXPECT_NEAR(fit.max_growth_m, (fit.enclosing.scale - fit.raw.scale).maxCoeff(), 1e-12);
  EXPECT_GT(fit.max_growth_m, 0.05);   // the outlier is 7 cm beyond the box
}

TEST(SuperquadricFit, NeedsLittleGrowthForCleanSamples) {
  const Points pts = testing::sample_box({0.08, 0.04, 0.02}, testing::make_pose({0.3, 0, 0}), 0.008);
  const SuperquadricFit fit = fit_superquadric(pts, 0.01);
  EXPECT_LT(fit.growth_factor, 1.08);
  EXPECT_LT(fit.rms_residual_m, 0.003);
}

TEST(SuperquadricFit, CeresFitterHonoursTheEnvelopeContract) {
  std::mt19937_64 rng(5);
  const CeresSuperquadricFitter fitter;
  const envelopes::EnvelopeFitter& as_interface = fitter;
  for (int trial = 0; trial < 3; ++trial) {
    Points pts = testing::sample_ellipsoid({0.05 + 0.02 * trial, 0.04, 0.03},
                                           testing::make_pose({0.1 * trial, 0, 0.2}, Eigen::Vector3d::UnitY(), trial), 300, rng);
    testing::add_noise(pts, 0.002, rng);
    const double margin = 0.01 * trial;
    const geometry::Superquadric env = as_interface.fit(pts, margin);
    for (const auto& p : pts) ASSERT_LE(env.inside_outside(p), 1.0) << "trial " << trial;
    for (const auto& p : pts) ASSERT_LE(env.inflated(margin).inside_outside(p), 1.0);
  }
}

TEST(SuperquadricFit, RejectsTooFewOrNonFinitePointsAndNegativeMargin) {
  const CeresSuperquadricFitter fitter;
  EXPECT_THROW(fitter.fit({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 0.01), std::invalid_argument);
  Points bad = testing::sample_box({0.05, 0.05, 0.05}, testing::make_pose({0, 0, 0}), 0.02);
  bad[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fitter.fit(bad, 0.01), std::invalid_argument);
  const Points good = testing::sample_box({0.05, 0.05, 0.05}, testing::make_pose({0, 0, 0}), 0.02);
  EXPECT_THROW(fitter.fit(good, -0.01), std::invalid_argument);
}

TEST(SuperquadricFit, ScaleFactorToContainIsOneOnTheSurfaceAndHomogeneous) {
  geometry::Superquadric sq;
  sq.scale = {0.2, 0.1, 0.05};
  sq.eps1 = 0.4;
  sq.eps2 = 0.8;
  const Eigen::Vector3d on_surface(0.0, 0.0, 0.05);
  EXPECT_NEAR(scale_factor_to_contain(sq, on_surface), 1.0, 1e-12);
  const Eigen::Vector3d x(0.07, -0.03, 0.02);
  EXPECT_NEAR(scale_factor_to_contain(sq, 3.0 * x), 3.0 * scale_factor_to_contain(sq, x), 1e-12);
  EXPECT_NEAR(std::pow(sq.inside_outside(x), sq.eps1 / 2), scale_factor_to_contain(sq, x), 1e-12);
  EXPECT_TRUE(std::isfinite(scale_factor_to_contain(sq, Eigen::Vector3d(1e6, 1e6, 1e6))));
}

}  // namespace
}  // namespace semsafe::perception

namespace semsafe::perception {
namespace {

// The analytic Jacobian of the surface residuals (normalisation frozen) agrees with central differences.
TEST(SuperquadricResidual, AnalyticJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  std::vector<Eigen::Vector3d> q;
  for (int i = 0; i < 12; ++i) q.emplace_back(u(rng), u(rng), u(rng));
  detail::FitBounds bounds;
  bounds.center_lo = Eigen::Vector3d::Constant(-0.05);
  bounds.center_hi = Eigen::Vector3d::Constant(0.05);
  bounds.scale_lo = Eigen::Vector3d::Constant(0.01);
  bounds.scale_hi = Eigen::Vector3d(0.2, 0.15, 0.1);
  detail::SurfaceResiduals cost(q, 0.01, bounds);
  std::vector<std::vector<double>> params = {{0.3, -0.5, 0.1}, {0.1, -0.2, 0.3}, {0.2, -0.3, 0.4}, {0.3, -0.4}};
  const int n = static_cast<int>(q.size());
  std::vector<double const*> ptrs;
  for (auto& p : params) ptrs.push_back(p.data());
  cost.set_weights(cost.gradient_weights(ptrs.data()));   // frozen, as within one solve
  std::vector<std::vector<double>> jac(4);
  std::vector<double*> jptrs;
  for (size_t b = 0; b < 4; ++b) {
    jac[b].resize(static_cast<size_t>(n) * params[b].size());
    jptrs.push_back(jac[b].data());
  }
  std::vector<double> r(static_cast<size_t>(n)), rp(static_cast<size_t>(n)), rm(static_cast<size_t>(n));
  ASSERT_TRUE(cost.Evaluate(ptrs.data(), r.data(), jptrs.data()));
  const double h = 1e-6;
  for (size_t b = 0; b < 4; ++b)
    for (size_t j = 0; j < params[b].size(); ++j) {
      const double keep = params[b][j];
      params[b][j] = keep + h;
      ASSERT_TRUE(cost.Evaluate(ptrs.data(), rp.data(), nullptr));
      params[b][j] = keep - h;
      ASSERT_TRUE(cost.Evaluate(ptrs.data(), rm.data(), nullptr));
      params[b][j] = keep;
      for (int i = 0; i < n; ++i) {
        const double numeric = (rp[static_cast<size_t>(i)] - rm[static_cast<size_t>(i)]) / (2 * h);
        EXPECT_NEAR(jac[b][static_cast<size_t>(i) * params[b].size() + j], numeric, 1e-5 * std::max(1.0, std::abs(numeric)))
            << "block " << b << " param " << j << " residual " << i;
      }
    }
}

}  // namespace
}  // namespace semsafe::perception
