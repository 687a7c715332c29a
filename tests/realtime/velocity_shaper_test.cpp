// The 1 kHz shaper as a specification: every sample within the margin-scaled FR3 acceleration and
// jerk limits (checked by finite differences, as the robot checks them), inside the velocity limits
// including the position-dependent ones, and converging exactly without overshoot.
#include <gtest/gtest.h>

#include <random>

#include "realtime/realtime_test_util.h"
#include "robot/realtime/velocity_shaper.h"

namespace semsafe::robot::realtime {
namespace {

using testing::constant;
using testing::finite_differences;
using testing::kRoundoff;

constexpr double kMargin = 0.9;

std::vector<Joints> run(VelocityShaper& s, const Joints& reference, const Joints& q, int samples) {
  std::vector<Joints> out;
  for (int i = 0; i < samples; ++i) out.push_back(s.step(reference, q));
  return out;
}

void expect_within_limits(const testing::Derivatives& d, const ShaperLimits& l) {
  for (int j = 0; j < 7; ++j) {
    EXPECT_LE(d.max_abs_velocity[j], l.velocity[j] * (1 + kRoundoff)) << "joint " << j + 1;
    EXPECT_LE(d.max_abs_acceleration[j], l.acceleration[j] * (1 + kRoundoff)) << "joint " << j + 1;
    EXPECT_LE(d.max_abs_jerk[j], l.jerk[j] * (1 + kRoundoff)) << "joint " << j + 1;
  }
}

TEST(ShaperLimits, AreTheFr3LimitsTimesTheMargin) {
  const auto l = ShaperLimits::fr3(kMargin);
  for (int j = 0; j < 7; ++j) {
    EXPECT_DOUBLE_EQ(l.velocity[j], kMargin * fr3::kDqMax[j]);
    EXPECT_DOUBLE_EQ(l.acceleration[j], kMargin * fr3::kDdqMax[j]);
    EXPECT_DOUBLE_EQ(l.jerk[j], kMargin * fr3::kDddqMax[j]);
  }
}

TEST(ShaperLimits, MarginOutsideZeroToOneIsRefused) {
  EXPECT_THROW(ShaperLimits::fr3(0.0), std::invalid_argument);
  EXPECT_THROW(ShaperLimits::fr3(1.2), std::invalid_argument);
  EXPECT_THROW(ShaperLimits::fr3(NAN), std::invalid_argument);
}

TEST(MaxAccelerationToReach, RampingItBackToZeroAtFullJerkChangesTheVelocityByExactlyE) {
  const double dt = 1e-3, delta = 4.5;
  for (double e : {1e-6, 4.4e-3, 4.5e-3, 0.0137, 0.5, 2.3}) {
    const double a0 = max_acceleration_to_reach(e, delta, dt);
    double a = a0, dv = 0;
    while (a > 0) {
      dv += a * dt;
      a = std::max(0.0, a - delta);
    }
    EXPECT_NEAR(dv, e, 1e-12 * (1 + e)) << "e = " << e;
  }
  EXPECT_EQ(max_acceleration_to_reach(0.0, delta, dt), 0.0);
  EXPECT_EQ(max_acceleration_to_reach(-1.0, delta, dt), 0.0);
}

TEST(VelocityShaper, StepChangeOfTheReferenceStaysWithinAccelerationAndJerkLimits) {
  const auto l = ShaperLimits::fr3(kMargin);
  VelocityShaper s(l);
  std::vector<Joints> all;
  // Up to the velocity limit of each joint, reverse to the other limit, then stop.
  Joints up, down;
  for (int j = 0; j < 7; ++j) up[j] = fr3::kDqMax[j], down[j] = -fr3::kDqMax[j];
  for (const Joints& ref : {up, down, constant(0.0)}) {
    auto part = run(s, ref, fr3::kReady, 1500);
    all.insert(all.end(), part.begin(), part.end());
  }
  expect_within_limits(finite_differences(all), l);
  EXPECT_TRUE(s.at_rest());
}

TEST(VelocityShaper, RandomStepSequencesStayWithinLimits) {
  const auto l = ShaperLimits::fr3(kMargin);
  VelocityShaper s(l);
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> hold(1, 60);
  std::vector<Joints> all;
  for (int k = 0; k < 200; ++k) {
    Joints ref;
    for (int j = 0; j < 7; ++j) ref[j] = 1.2 * fr3::kDqMax[j] * unit(rng);  // beyond the limits, too
    auto part = run(s, ref, fr3::kReady, hold(rng));
    all.insert(all.end(), part.begin(), part.end());
  }
  expect_within_limits(finite_differences(all), l);
}

TEST(VelocityShaper, ReachesAStepTargetExactlyWithoutOvershoot) {
  VelocityShaper s(ShaperLimits::fr3(kMargin));
  const Joints ref = {0.5, -0.3, 1.0, 0.01, -2.0, 0.7, 3.1};
  const auto out = run(s, ref, fr3::kReady, 800);
  for (int j = 0; j < 7; ++j) {
    for (const auto& v : out) EXPECT_LE(std::abs(v[j]), std::abs(ref[j]) * (1 + 1e-12)) << "joint " << j + 1;
    EXPECT_EQ(out.back()[j], ref[j]) << "joint " << j + 1;
    EXPECT_EQ(s.acceleration()[j], 0.0) << "joint " << j + 1;
  }
}

TEST(VelocityShaper, TakesAboutTheTimeOptimalDurationForALargeStep) {
  // 0 -> 2 rad/s at 9 rad/s^2 and 4500 rad/s^3: 2/9 s plus one jerk ramp (2 ms), give or take samples.
  VelocityShaper s(ShaperLimits::fr3(kMargin));
  int samples = 0;
  while (s.step(constant(2.0), fr3::kReady)[0] < 2.0 && samples < 1000) ++samples;
  EXPECT_NEAR((samples + 1) * 1e-3, 2.0 / 9.0 + 2e-3, 2e-3);
}

TEST(VelocityShaper, ComesExactlyToRestFromFullSpeed) {
  VelocityShaper s(ShaperLimits::fr3(kMargin));
  run(s, constant(2.0), fr3::kReady, 400);
  run(s, constant(0.0), fr3::kReady, 400);
  EXPECT_TRUE(s.at_rest());
}

TEST(VelocityShaper, NonFiniteReferenceOrPositionBrakesToRest) {
  VelocityShaper s(ShaperLimits::fr3(kMargin));
  run(s, constant(1.0), fr3::kReady, 300);
  const Joints nan_ref = constant(NAN);
  auto out = run(s, nan_ref, fr3::kReady, 400);
  for (const auto& v : out)
    for (double x : v) EXPECT_TRUE(std::isfinite(x));
  EXPECT_TRUE(s.at_rest());
  run(s, constant(1.0), fr3::kReady, 300);
  out = run(s, constant(1.0), constant(NAN), 400);
  EXPECT_TRUE(s.at_rest());
}

TEST(VelocityShaper, TightenedPositionDependentCurveLiesBelowTheFr3Curve) {
  const auto l = ShaperLimits::fr3(kMargin);
  VelocityShaper s(l);
  for (int j = 0; j < 7; ++j) {
    for (int i = 0; i <= 2000; ++i) {
      const double q = fr3::kQMin[j] + (fr3::kQMax[j] - fr3::kQMin[j]) * i / 2000.0;
      EXPECT_LE(s.upper_bound(j, q, 0.0), kMargin * fr3::upper_velocity_limit(j, q) + 1e-12) << j << " " << q;
      EXPECT_GE(s.lower_bound(j, q, 0.0), kMargin * fr3::lower_velocity_limit(j, q) - 1e-12) << j << " " << q;
    }
  }
}

// Drives every joint at full speed into its upper (sign +1) or lower (-1) limit, integrating the
// command as the robot would, and checks each sample against the FR3's position-dependent limit.
void drive_into_limit(double sign) {
  const auto l = ShaperLimits::fr3(kMargin);
  VelocityShaper s(l);
  Joints q;
  for (int j = 0; j < 7; ++j) {
    const double limit = sign > 0 ? fr3::kQMax[j] : fr3::kQMin[j];
    q[j] = limit - sign * 0.8;  // close enough that full speed is reached only for the fast joints
  }
  std::vector<Joints> out;
  Joints ref, closest{};  // largest fraction of the FR3 curve used, per joint
  for (int j = 0; j < 7; ++j) ref[j] = sign * fr3::kDqMax[j];
  for (int i = 0; i < 3000; ++i) {
    const Joints v = s.step(ref, q);
    out.push_back(v);
    for (int j = 0; j < 7; ++j) {
      EXPECT_LE(v[j], kMargin * fr3::upper_velocity_limit(j, q[j]) + 1e-9) << "joint " << j + 1 << " at " << q[j];
      EXPECT_GE(v[j], kMargin * fr3::lower_velocity_limit(j, q[j]) - 1e-9) << "joint " << j + 1 << " at " << q[j];
      const double curve = sign > 0 ? fr3::upper_velocity_limit(j, q[j]) : fr3::lower_velocity_limit(j, q[j]);
      if (std::abs(curve) > 0.2) closest[j] = std::max(closest[j], v[j] / curve);
      q[j] += v[j] * kSamplePeriodS;
    }
  }
  expect_within_limits(finite_differences(out), l);
  for (int j = 0; j < 7; ++j) {
    // The approach to the curve's zero is asymptotic: the joint creeps to a halt.
    EXPECT_LT(std::abs(out.back()[j]), 1e-6) << "joint " << j + 1 << " comes to rest";
    EXPECT_GT(closest[j], 0.6) << "joint " << j + 1 << " ran close to the curve (the check has teeth)";
    EXPECT_LT(sign * q[j], sign * (sign > 0 ? fr3::kQMax[j] : fr3::kQMin[j])) << "joint " << j + 1;
  }
}

TEST(VelocityShaper, PositionDependentUpperLimitRespectedDrivingIntoTheUpperJointLimit) { drive_into_limit(+1); }
TEST(VelocityShaper, PositionDependentLowerLimitRespectedDrivingIntoTheLowerJointLimit) { drive_into_limit(-1); }

}  // namespace
}  // namespace semsafe::robot::realtime
