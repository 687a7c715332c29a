// JointPositionBarrier and the joint velocity box.
#include <gtest/gtest.h>

#include "barrier_test_util.h"
#include "filter/barriers/joint_position_barrier.h"
#include "filter/barriers/joint_velocity_bounds.h"

namespace semsafe::filter {
namespace {

using testing::to_vector;

const ClassK kLimAlpha{ClassKShape::kLinear, 5.0, 1.0};

TEST(JointPositionBarrier, NamesRowsByJointAndSide) {
  JointPositionBarrier barrier(kLimAlpha, 0.02);
  EXPECT_EQ(barrier.num_groups(), 14);
  EXPECT_EQ(barrier.group_names()[7], "h_lim_q4_max");
  EXPECT_EQ(barrier.group_names()[0], "h_lim_q1_min");
}

TEST(JointPositionBarrier, ValuesAreDistancesToTheLimitsMinusTheMargin) {
  JointPositionBarrier barrier(kLimAlpha, 0.02);
  const auto groups = testing::evaluate_at(barrier, to_vector(fr3::kReady));
  EXPECT_NEAR(groups[7], fr3::kQMax[3] - 0.02 - fr3::kReady[3], 1e-12);
  EXPECT_NEAR(groups[6], fr3::kReady[3] - (fr3::kQMin[3] + 0.02), 1e-12);
}

TEST(JointPositionBarrier, RowPushesAwayFromTheLimitWithMinusAlpha) {
  JointPositionBarrier barrier(kLimAlpha, 0.02);
  Vector7d q = to_vector(fr3::kReady);
  q[3] = fr3::kQMax[3] - 0.05;
  const auto rows = testing::rows_at(barrier, q);
  const auto& row = rows.at("h_lim_q4_max");
  EXPECT_EQ(row.a, -RowVector7d::Unit(3));
  EXPECT_NEAR(row.b, -5.0 * 0.03, 1e-12);
}

TEST(JointPositionBarrier, RowsFarFromTheLimitsAreRedundantInsideTheVelocityBox) {
  JointPositionBarrier barrier(kLimAlpha, 0.02);
  const Vector7d q = to_vector(fr3::kReady);
  Fr3Kinematics kin;
  kin.update(q);
  RobotSpheres spheres;
  ConstraintRows rows;
  rows.reserve(barrier.max_rows());
  const VelocityBox box = joint_velocity_bounds(q, 1.0);
  rows.begin(box.lower, box.upper);
  std::vector<double> groups(14, 0.0);
  BarrierStep step{kin, spheres, rows, groups.data()};
  EXPECT_EQ(barrier.append_rows(step), 0);
  EXPECT_EQ(rows.candidates(), 14);
}

TEST(JointVelocityBounds, AreTheNominalLimitsMidRange) {
  const VelocityBox box = joint_velocity_bounds(to_vector(fr3::kReady), 1.0);
  EXPECT_DOUBLE_EQ(box.upper[0], 2.62);
  EXPECT_DOUBLE_EQ(box.lower[4], -5.26);
}

TEST(JointVelocityBounds, BrakeToZeroAtThePositionLimitsAndContainZero) {
  Vector7d q = to_vector(fr3::kReady);
  q[1] = fr3::kQMax[1];
  q[5] = fr3::kQMin[5] - 0.1;   // beyond the limit
  const VelocityBox box = joint_velocity_bounds(q, 1.0);
  EXPECT_EQ(box.upper[1], 0.0);
  EXPECT_LT(box.lower[1], 0.0);
  EXPECT_EQ(box.lower[5], 0.0);
  EXPECT_GT(box.upper[5], 0.0);
  EXPECT_TRUE(((box.lower.array() <= 0.0) && (box.upper.array() >= 0.0)).all());
}

TEST(JointVelocityBounds, ScaleShrinksBothSides) {
  const VelocityBox full = joint_velocity_bounds(to_vector(fr3::kReady), 1.0);
  const VelocityBox half = joint_velocity_bounds(to_vector(fr3::kReady), 0.5);
  EXPECT_TRUE(half.upper.isApprox(0.5 * full.upper));
  EXPECT_TRUE(half.lower.isApprox(0.5 * full.lower));
}

}  // namespace
}  // namespace semsafe::filter
