// The tracking monitor: a departure of the measured motion from the certified command, or a barrier
// falling below -epsilon after a certified tick, trips it; the stop it then commands respects the
// FR3 acceleration limit and ends at rest; normal tracking (with noise and transients below the
// bound) never trips it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "filter/tracking_monitor.h"

namespace semsafe::filter {
namespace {

using V = TrackingMonitor::Vector7d;
constexpr double kDt = 1.0 / 45.0;

// A synthetic arm: each tick it moves by (gain * u + noise) dt.
struct SyntheticArm {
  V q = V::Zero();
  std::mt19937 rng{7};
  void tick(const V& u, double gain, double noise_rad_s) {
    std::normal_distribution<double> n(0.0, noise_rad_s);
    for (int j = 0; j < 7; ++j) q[j] += (gain * u[j] + n(rng)) * kDt;
  }
};

V command_at(int k) {   // a smooth, non-trivial certified command (rad/s)
  V u;
  for (int j = 0; j < 7; ++j) u[j] = 0.8 * std::sin(0.05 * k + j);
  return u;
}

TEST(TrackingMonitor, NormalTrackingWithNoiseAndOneTickTransientsNeverTrips) {
  TrackingMonitor m;
  SyntheticArm arm;
  const std::vector<double> h = {0.5, 0.2};
  for (int k = 0; k < 5000; ++k) {
    EXPECT_FALSE(m.observe(arm.q, h, kDt)) << "step " << k;
    const V u = command_at(k);
    m.sent(u, true);
    // Every 50th tick a single-tick transient (a command jump the servo takes a tick to follow).
    arm.tick(u, k % 50 == 0 ? 0.6 : 1.0, 0.01);
  }
  EXPECT_EQ(m.fault(), TrackingFault::kNone);
}

TEST(TrackingMonitor, AnArmThatMovesAtHalfTheCertifiedSpeedTripsWithinThePersistence) {
  TrackingMonitor m;
  SyntheticArm arm;
  const std::vector<double> h = {0.5};
  int tripped_at = -1;
  for (int k = 0; k < 200 && tripped_at < 0; ++k) {
    if (m.observe(arm.q, h, kDt)) {
      tripped_at = k;
      break;
    }
    const V u = V::Constant(1.0);
    m.sent(u, true);
    arm.tick(u, k < 100 ? 1.0 : 0.5, 0.0);   // from step 100 the arm does half of what it is told
  }
  // The first slow tick is judged at step 101; two consecutive ticks over the bound: step 102.
  EXPECT_EQ(tripped_at, 102);
  EXPECT_EQ(m.fault(), TrackingFault::kVelocityDeparture);
  EXPECT_NEAR(m.fault_value(), 0.5, 1e-9);
}

TEST(TrackingMonitor, UncertifiedTicksAreNotJudged) {
  TrackingMonitor m;
  SyntheticArm arm;
  const std::vector<double> h = {0.5};
  for (int k = 0; k < 100; ++k) {
    EXPECT_FALSE(m.observe(arm.q, h, kDt));
    m.sent(V::Constant(1.0), false);   // e.g. a safe stop or a relaxed step
    arm.tick(V::Constant(1.0), 0.0, 0.0);
  }
}

TEST(TrackingMonitor, ABarrierFallingBelowEpsilonAfterACertifiedTickTripsAtOnce) {
  TrackingMonitor m;
  const V q = V::Zero();
  EXPECT_FALSE(m.observe(q, {0.3, 0.004}, kDt));
  m.sent(V::Zero(), true);
  EXPECT_FALSE(m.observe(q, {0.3, -0.009}, kDt));   // within -epsilon
  m.sent(V::Zero(), true);
  EXPECT_TRUE(m.observe(q, {0.3, -0.02}, kDt));
  EXPECT_EQ(m.fault(), TrackingFault::kBarrierBelowEpsilon);
  EXPECT_EQ(m.fault_group(), 1);
  EXPECT_DOUBLE_EQ(m.fault_value(), -0.02);
}

TEST(TrackingMonitor, ARecoveryFromInsideAnEnvelopeIsNotAFault) {
  // A start inside the filter's envelope: h < -epsilon but rising under certified steps.
  TrackingMonitor m;
  double h = -0.5;
  for (int k = 0; k < 100; ++k) {
    EXPECT_FALSE(m.observe(V::Zero(), {h}, kDt)) << k;
    m.sent(V::Zero(), true);
    h += 0.01;
  }
}

TEST(TrackingMonitor, AnUnevaluableBarrierCountsAsViolated) {
  TrackingMonitor m;
  EXPECT_FALSE(m.observe(V::Zero(), {0.2}, kDt));
  m.sent(V::Zero(), true);
  EXPECT_TRUE(m.observe(V::Zero(), {std::nan("")}, kDt));
}

TEST(TrackingMonitor, TheStopDeceleratesWithinTheFr3AccelerationLimitToRestAndLatches) {
  TrackingMonitor m;
  V u;
  u << 2.0, -1.5, 0.3, -0.05, 4.0, -3.0, 0.0;
  EXPECT_FALSE(m.observe(V::Zero(), {0.2}, kDt));
  m.sent(u, true);
  ASSERT_TRUE(m.observe(V::Zero(), {-0.5}, kDt));
  V prev = u;
  int steps = 0;
  for (; steps < 100 && prev.cwiseAbs().maxCoeff() > 0; ++steps) {
    const V next = m.stop_command(kDt);
    for (int j = 0; j < 7; ++j) {
      EXPECT_LE(std::abs(next[j] - prev[j]), fr3::kDdqMax[j] * kDt + 1e-12) << "joint " << j;
      EXPECT_LE(std::abs(next[j]), std::abs(prev[j]) + 1e-12) << "never speeds up";
      EXPECT_GE(next[j] * u[j], 0.0) << "never reverses";
    }
    m.sent(next, false);
    prev = next;
    EXPECT_TRUE(m.observe(V::Zero(), {0.9}, kDt)) << "latched even when the barrier clears";
  }
  EXPECT_EQ(prev.cwiseAbs().maxCoeff(), 0.0);
  // 4 rad/s at 10 rad/s^2 is 0.4 s: ceil(0.4 / dt) ticks.
  EXPECT_EQ(steps, static_cast<int>(std::ceil(4.0 / (fr3::kDdqMax[4] * kDt) - 1e-9)));
  EXPECT_EQ(m.stop_command(kDt), V::Zero());
}

}  // namespace
}  // namespace semsafe::filter
