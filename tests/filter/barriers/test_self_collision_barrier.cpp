// SelfCollisionBarrier: sphere pairs of non-excluded bodies, h = distance - radii.
#include "filter/barriers/self_collision_barrier.h"

#include <gtest/gtest.h>

#include "barrier_test_util.h"

namespace semsafe::filter {
namespace {

using testing::to_vector;

const ClassK kSelfAlpha{ClassKShape::kLinear, 5.0, 1.0};

TEST(SelfCollisionBarrier, EveryNonExcludedPairIsClearAtReadyAndHome) {
  RobotSpheres spheres;
  SelfCollisionBarrier barrier(spheres, kSelfAlpha, 0.05);
  for (const auto& q : {fr3::kReady, fr3::kHome}) {
    const auto groups = testing::evaluate_at(barrier, to_vector(q));
    for (int g = 0; g < barrier.num_groups(); ++g) EXPECT_GT(groups[g], 0.0) << barrier.group_names()[g];
  }
}

TEST(SelfCollisionBarrier, HasNoPairOfExcludedBodies) {
  RobotSpheres spheres;
  SelfCollisionBarrier barrier(spheres, kSelfAlpha, 0.05);
  for (const std::string& name : barrier.group_names()) {
    EXPECT_EQ(name.find("link3_link4"), std::string::npos);
    EXPECT_EQ(name.find("link6_hand"), std::string::npos);
  }
  const auto& names = barrier.group_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "h_self_link2_hand"), names.end());
  EXPECT_GT(barrier.num_pairs(), 500);
}

TEST(SelfCollisionBarrier, FoldedArmBringsTheHandIntoLink1AndGivesNegativeH) {
  // Shoulder back, elbow fully folded, wrist straight: the hand swings into link1/link2.
  Vector7d q = to_vector(fr3::kReady);
  q[1] = -1.8;
  q[3] = -3.0;
  q[5] = 0.5;
  RobotSpheres spheres;
  SelfCollisionBarrier barrier(spheres, kSelfAlpha, 0.05);
  const auto groups = testing::evaluate_at(barrier, q);
  const auto& names = barrier.group_names();
  const int link1_hand = static_cast<int>(std::find(names.begin(), names.end(), "h_self_link1_hand") - names.begin());
  EXPECT_LT(groups[link1_hand], 0.0);
}

TEST(SelfCollisionBarrier, RowsAreJointSpaceGradientsOfH) {
  Vector7d q = to_vector(fr3::kReady);
  q[3] = -2.9;   // elbow folded: hand near link1/link2 so that rows exist
  q[5] = 3.0;
  RobotSpheres spheres;
  SelfCollisionBarrier barrier(spheres, kSelfAlpha, 0.3);
  testing::expect_rows_match_finite_differences(barrier, q, 1e-5);
}

TEST(SelfCollisionBarrier, FarPairsArePruned) {
  RobotSpheres spheres;
  SelfCollisionBarrier barrier(spheres, kSelfAlpha, 0.02);
  EXPECT_LT(testing::rows_at(barrier, to_vector(fr3::kReady)).size(), 50u);
}

}  // namespace
}  // namespace semsafe::filter
