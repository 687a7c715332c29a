// EnvironmentCollisionBarrier: robot spheres against grown object parts, far pairs pruned.
#include "filter/barriers/environment_collision_barrier.h"

#include <gtest/gtest.h>

#include "barrier_test_util.h"

namespace semsafe::filter {
namespace {

using testing::rows_at;
using testing::to_vector;

// A book block just below the hand at ready (TCP at (0.307, 0, 0.487), fingers around z 0.49).
CollisionObjectSpec books_below_hand() {
  geometry::Superquadric s;
  s.center = Eigen::Vector3d(0.31, 0.0, 0.38);
  s.scale = Eigen::Vector3d(0.1, 0.15, 0.05);
  s.eps1 = s.eps2 = 0.25;
  return {"books", {s}, ClassK{}};
}

TEST(EnvironmentCollisionBarrier, OnlyNearPairsBecomeRows) {
  RobotSpheres spheres;
  EnvironmentCollisionBarrier barrier({books_below_hand()}, spheres, 0.1);
  const auto rows = rows_at(barrier, to_vector(fr3::kReady));
  EXPECT_GT(rows.size(), 0u);
  EXPECT_LT(rows.size(), static_cast<std::size_t>(barrier.max_rows()) / 2);
  for (const auto& [name, row] : rows) {
    EXPECT_TRUE(name.rfind("h_env_hand", 0) == 0 || name.rfind("h_env_link7", 0) == 0 || name.rfind("h_env_link6", 0) == 0) << name;
  }
}

TEST(EnvironmentCollisionBarrier, FarObjectGivesNoRowsAndInfiniteGroups) {
  CollisionObjectSpec far = books_below_hand();
  far.parts[0].center = Eigen::Vector3d(5, 5, 5);
  RobotSpheres spheres;
  EnvironmentCollisionBarrier barrier({far}, spheres, 0.1);
  std::vector<double> groups;
  EXPECT_TRUE(rows_at(barrier, to_vector(fr3::kReady), {}, &groups).empty());
  for (double h : groups) EXPECT_EQ(h, std::numeric_limits<double>::infinity());
  for (double h : testing::evaluate_at(barrier, to_vector(fr3::kReady))) EXPECT_GT(h, 1.0);
}

TEST(EnvironmentCollisionBarrier, GroupsArePerBodyAndObject) {
  RobotSpheres spheres;
  EnvironmentCollisionBarrier barrier({books_below_hand()}, spheres, 0.1);
  const auto& names = barrier.group_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "h_env_link5_books"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "h_env_hand_books"), names.end());
  // Every body but the base, which never moves (no rows and no group).
  EXPECT_EQ(barrier.num_groups(), fr3::kNumBodies - 1);
  EXPECT_EQ(std::find(names.begin(), names.end(), "h_env_link0_books"), names.end());
}

TEST(EnvironmentCollisionBarrier, RowsAreJointSpaceGradientsOfH) {
  RobotSpheres spheres;
  EnvironmentCollisionBarrier barrier({books_below_hand()}, spheres, 0.1);
  testing::expect_rows_match_finite_differences(barrier, to_vector(fr3::kReady), 1e-4);
}

TEST(EnvironmentCollisionBarrier, SphereOverlappingThePartHasNegativeH) {
  CollisionObjectSpec touching = books_below_hand();
  touching.parts[0].center.z() = 0.44;   // top face at 0.49: the finger tips (down to 0.478) reach into it
  RobotSpheres spheres;
  EnvironmentCollisionBarrier barrier({touching}, spheres, 0.1);
  const auto groups = testing::evaluate_at(barrier, to_vector(fr3::kReady));
  const auto& names = barrier.group_names();
  const int hand = static_cast<int>(std::find(names.begin(), names.end(), "h_env_hand_books") - names.begin());
  EXPECT_LT(groups[hand], 0.0);
}

TEST(EnvironmentCollisionBarrier, StaticBaseSpheresGiveNoRows) {
  geometry::Superquadric around_base;
  around_base.center = Eigen::Vector3d(-0.05, 0, 0.085);
  around_base.scale = Eigen::Vector3d(0.05, 0.05, 0.02);
  RobotSpheres spheres;
  EnvironmentCollisionBarrier barrier({{"plate", {around_base}, ClassK{}}}, spheres, 0.05);
  for (const auto& [name, row] : rows_at(barrier, to_vector(fr3::kReady))) EXPECT_NE(name.rfind("h_env_link0", 0), 0u) << name;
}

TEST(EnvironmentCollisionBarrier, HeldObjectSpheresAreChecked) {
  HeldObject cup;
  cup.spheres = {{Eigen::Vector3d(0, 0, 0.06), 0.04}};
  RobotSpheres spheres(cup);
  EnvironmentCollisionBarrier barrier({books_below_hand()}, spheres, 0.1);
  const auto rows = rows_at(barrier, to_vector(fr3::kReady), cup);
  EXPECT_TRUE(rows.count("h_env_held0_books"));
}

}  // namespace
}  // namespace semsafe::filter
