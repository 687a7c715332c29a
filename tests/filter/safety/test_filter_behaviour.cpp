// Single-step behaviour of the safety filter: pass-through of safe commands, relaxation order,
// safe stops within the deceleration limits, and finite output for bad or degenerate input.
#include <gtest/gtest.h>

#include "filter_test_scene.h"

namespace semsafe::filter {
namespace {

using namespace testing;

FilterSettings free_settings() { return FilterSettings{}; }

context::SemanticContext free_rotation_context() {
  context::SemanticContext c = cup_of_water_context();
  c.rotation = context::Rotation::kFree;
  return c;
}

TEST(SafetyFilter, ReturnsASafeCommandUnchanged) {
  const FilterSettings s = free_settings();
  SafetyFilter filter(s, laptop_books_scene(s, free_rotation_context()));
  Vector7d u_cmd;
  u_cmd << 0.05, -0.03, 0.02, 0.04, -0.05, 0.03, 0.1;
  const FilterResult r = filter.certify(start_q(), u_cmd);
  EXPECT_EQ(r.status, FilterStatus::kCertified);
  EXPECT_LT((r.u_cert - u_cmd).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(r.num_active, 0);
}

TEST(SafetyFilter, ModifiesACommandThatWouldEnterTheLaptopColumn) {
  const FilterSettings s = free_settings();
  SafetyFilter filter(s, laptop_books_scene(s, free_rotation_context()));
  // Move the TCP towards -y, into the column above the laptop, fast.
  DiffIk ik;
  Vector6d twist = Vector6d::Zero();
  twist[1] = -0.5;
  const Vector7d q = start_q();
  const Vector7d u_cmd = ik.solve(q, twist);
  const FilterResult r = filter.certify(q, u_cmd);
  EXPECT_EQ(r.status, FilterStatus::kCertified);
  EXPECT_GT((r.u_cert - u_cmd).norm(), 1e-3);
  EXPECT_GT(r.num_active, 0);
}

TEST(SafetyFilter, ReportsEveryRowWithItsLogName) {
  const FilterSettings s = free_settings();
  SafetyFilter filter(s, laptop_books_scene(s));
  const FilterResult r = filter.certify(start_q(), Vector7d::Zero());
  EXPECT_GT(r.num_candidates, static_cast<int>(r.rows.size()));
  for (const RowReport& row : r.rows) EXPECT_EQ(row.name->rfind("h_", 0), 0u) << *row.name;
  const auto& g = filter.group_names();
  for (const char* name : {"h_sem_laptop_above", "h_sem_laptop_around", "h_env_hand_books", "h_self_link2_hand", "h_lim_q4_max"}) {
    EXPECT_NE(std::find(g.begin(), g.end(), name), g.end()) << name;
  }
  EXPECT_EQ(r.group_h.size(), g.size());
}

TEST(SafetyFilter, RejectsANonFiniteJointPositionIntoASafeStop) {
  const FilterSettings s = free_settings();
  SafetyFilter filter(s, laptop_books_scene(s));
  Vector7d q = start_q();
  q[2] = NAN;
  const FilterResult r = filter.certify(q, Vector7d::Constant(0.1));
  EXPECT_EQ(r.status, FilterStatus::kSafeStop);
  EXPECT_STREQ(r.reason, "non-finite joint positions");
  EXPECT_TRUE(r.u_cert.allFinite());
}

TEST(SafetyFilter, RejectsANonFiniteCommandIntoASafeStop) {
  const FilterSettings s = free_settings();
  SafetyFilter filter(s, laptop_books_scene(s));
  Vector7d u = Vector7d::Zero();
  u[4] = std::numeric_limits<double>::infinity();
  const FilterResult r = filter.certify(start_q(), u);
  EXPECT_EQ(r.status, FilterStatus::kSafeStop);
  EXPECT_STREQ(r.reason, "non-finite command");
  EXPECT_TRUE(r.u_cert.allFinite());
  EXPECT_EQ(filter.safe_stops(), 1);
}

TEST(SafetyFilter, GivesFiniteOutputFarOutsideTheJointRange) {
  const FilterSettings s = free_settings();
  SafetyFilter filter(s, laptop_books_scene(s));
  const FilterResult r = filter.certify(Vector7d::Constant(1e3), Vector7d::Constant(1.0));
  EXPECT_TRUE(r.u_cert.allFinite());
  for (double h : r.group_h) EXPECT_FALSE(std::isnan(h));
}

TEST(SafetyFilter, GivesFiniteOutputAtASingularPose) {
  // q = 0: the arm stretched straight up, a kinematic singularity of the TCP Jacobian.
  const FilterSettings s = free_settings();
  SafetyFilter filter(s, laptop_books_scene(s));
  DiffIk ik;
  Vector6d twist;
  twist << 0.3, 0.3, 0.3, 1.0, 1.0, 1.0;
  Vector7d q = Vector7d::Zero();
  q[3] = -0.2;   // just inside the J4 range
  q[5] = 0.5;
  const Vector7d u_cmd = ik.solve(q, twist);
  EXPECT_TRUE(u_cmd.allFinite());
  const FilterResult r = filter.certify(q, u_cmd);
  EXPECT_TRUE(r.u_cert.allFinite());
  EXPECT_NE(r.status, FilterStatus::kSafeStop);
}

TEST(SafetyFilter, RelaxesSemanticRowsFirstAndCountsTheStep) {
  // The TCP inside the laptop column with a gain that demands an impossible escape rate.
  FilterSettings s = free_settings();
  s.alpha_sem.gamma = 1e5;
  SafetyFilter filter(s, laptop_books_scene(s, free_rotation_context()));
  Vector7d q = start_q();
  q[0] = -0.35;   // TCP over the keyboard
  ASSERT_LT(group_value(filter, q, "h_sem_laptop_above"), 0.0);
  const FilterResult r = filter.certify(q, Vector7d::Zero());
  EXPECT_EQ(r.status, FilterStatus::kRelaxed);
  EXPECT_GT(r.slack_sem, 0.0);
  EXPECT_EQ(r.slack_env, 0.0);
  EXPECT_EQ(filter.relaxed_steps(), 1);
  EXPECT_TRUE(r.u_cert.allFinite());
}

TEST(SafetyFilter, RelaxesEnvironmentRowsOnlyWhenSemanticRelaxationIsNotEnough) {
  FilterSettings s = free_settings();
  s.alpha_env.gamma = 1e5;
  SafetyFilter filter(s, laptop_books_scene(s, free_rotation_context()));
  // The TCP driven (unfiltered) down into the table top.
  DiffIk ik;
  Vector7d q = start_q();
  for (int k = 0; k < 200 && tcp_position(q).z() > -0.03; ++k) {
    Vector6d twist = Vector6d::Zero();
    twist.head<3>() = 0.3 * (Eigen::Vector3d(0.3, 0.1, -0.05) - tcp_position(q)).normalized();
    q += ik.solve(q, twist) * s.dt_s;
  }
  ASSERT_LT(kind_minima(filter, q).env, 0.0);
  const FilterResult r = filter.certify(q, Vector7d::Zero());
  EXPECT_EQ(r.status, FilterStatus::kRelaxed);
  EXPECT_GT(r.slack_env, 0.0);
  EXPECT_STREQ(r.reason, "semantic and environment rows relaxed");
}

TEST(SafetyFilter, ImpossibleJointLimitRecoveryGivesASafeStopWithinTheDecelerationLimits) {
  FilterSettings s = free_settings();
  s.alpha_lim.gamma = 40.0;   // demands |u4| >= 40 * 0.14 rad/s > the 2.62 rad/s limit
  SafetyFilter filter(s, laptop_books_scene(s, free_rotation_context()));
  Vector7d u_cmd;
  u_cmd << 0.3, -0.2, 0.25, 0.3, -0.4, 0.2, 0.5;
  const FilterResult first = filter.certify(start_q(), u_cmd);
  ASSERT_EQ(first.status, FilterStatus::kCertified);
  Vector7d q = start_q();
  q[3] = fr3::kQMax[3] + 0.12;   // J4 beyond its upper limit
  const FilterResult r = filter.certify(q, u_cmd);
  EXPECT_EQ(r.status, FilterStatus::kSafeStop);
  EXPECT_STREQ(r.reason, "infeasible with semantic and environment rows relaxed");
  for (int j = 0; j < 7; ++j) {
    EXPECT_LE(std::fabs(r.u_cert[j] - first.u_cert[j]), fr3::kDdqMax[j] * s.dt_s + 1e-12) << j;
    EXPECT_LE(std::fabs(r.u_cert[j]), std::fabs(first.u_cert[j]) + 1e-12) << j;
  }
  EXPECT_EQ(filter.safe_stops(), 1);
}

TEST(SafetyFilter, CapturesTheFirstStatesRotationWhenNoneWasSet) {
  const FilterSettings s;
  SafetyFilter filter(s, laptop_books_scene(s));   // constrained rotation, no desired rotation given
  const FilterResult r = filter.certify(start_q(), Vector7d::Zero());
  EXPECT_LT(r.u_cert.norm(), 1e-9);   // already at the desired rotation: nothing to correct
}

TEST(SafetyFilter, RepeatedSafeStopsBringTheRobotToRest) {
  FilterSettings s = free_settings();
  SafetyFilter filter(s, laptop_books_scene(s));
  Vector7d u_cmd = Vector7d::Constant(0.2);
  filter.certify(start_q(), u_cmd);
  Vector7d q = start_q();
  q[0] = NAN;
  FilterResult r = filter.make_result();
  for (int k = 0; k < 5; ++k) filter.certify(q, u_cmd, r);
  EXPECT_EQ(r.u_cert.norm(), 0.0);   // 0.2 rad/s at 10 rad/s^2 and 45 Hz: at rest after one step
}

TEST(SafetyFilter, RejectsInvalidSettingsNamingTheField) {
  FilterSettings s;
  s.caution_weight = 1.5;
  try {
    SafetyFilter filter(s, FilterScene{});
    FAIL() << "no exception";
  } catch (const SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find("caution_weight"), std::string::npos);
  }
}

}  // namespace
}  // namespace semsafe::filter
