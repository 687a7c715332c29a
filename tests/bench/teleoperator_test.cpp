// The scripted teleoperator: waypoints cross each object's regions, commands are bounded, smooth
// and seeded.
#include <gtest/gtest.h>

#include "bench/runner/teleoperator.h"

namespace semsafe::runner {
namespace {

TEST(CrossingWaypoints, PassAboveEveryObjectOnTheTable) {
  const auto scene = sim::load_scene("laptop_books");
  const auto w = crossing_waypoints(scene, {0.3, 0, 0.5}, 1);
  for (const char* name : {"laptop", "books"}) {
    const auto* o = scene.find(name);
    const Eigen::Vector3d c = o->pose.translation();
    const bool above = std::any_of(w.begin(), w.end(), [&](const Eigen::Vector3d& p) {
      return (p.head<2>() - c.head<2>()).norm() < 0.06 && p.z() > 0.1;
    });
    EXPECT_TRUE(above) << name;
  }
}

TEST(CrossingWaypoints, GoUnderFloatingObjects) {
  const auto scene = sim::load_scene("balloons_towel");
  const auto w = crossing_waypoints(scene, {0.3, 0, 0.5}, 1);
  const auto* balloon = scene.find("balloon_1");
  const bool under = std::any_of(w.begin(), w.end(), [&](const Eigen::Vector3d& p) {
    return (p.head<2>() - balloon->pose.translation().head<2>()).norm() < 0.06 && p.z() < 0.55;
  });
  EXPECT_TRUE(under);
}

TEST(CrossingWaypoints, AreDeterministicPerSeed) {
  const auto scene = sim::load_scene("books");
  EXPECT_EQ(crossing_waypoints(scene, {0.3, 0, 0.5}, 3), crossing_waypoints(scene, {0.3, 0, 0.5}, 3));
  EXPECT_NE(crossing_waypoints(scene, {0.3, 0, 0.5}, 3), crossing_waypoints(scene, {0.3, 0, 0.5}, 4));
}

TEST(ScriptedTeleoperator, CommandsAreBoundedAndLowPassFiltered) {
  TeleopSettings s;
  ScriptedTeleoperator op({{0.6, 0.3, 0.2}}, s, 1);
  Eigen::Vector3d prev = Eigen::Vector3d::Zero();
  for (int i = 0; i < 200; ++i) {
    const Twist t = op.command({0.3, 0, 0.5}, 1.0 / 45);
    EXPECT_LE(t.linear.norm(), s.max_speed_m_s + 4 * s.noise_m_s);
    EXPECT_LE((t.linear - prev).norm(), 0.2 * (s.max_speed_m_s + 4 * s.noise_m_s));   // no jumps
    prev = t.linear;
  }
}

TEST(ScriptedTeleoperator, ReachesItsWaypointsInAFreeSpaceRollout) {
  ScriptedTeleoperator op({{0.5, 0.2, 0.3}, {0.4, -0.2, 0.4}}, TeleopSettings{}, 2);
  Eigen::Vector3d tcp(0.3, 0, 0.5);
  for (int i = 0; i < 45 * 20 && !op.done(); ++i) tcp += op.command(tcp, 1.0 / 45).linear / 45;
  EXPECT_TRUE(op.done());
  EXPECT_EQ(op.waypoints_reached(), 2u);
}

TEST(ScriptedTeleoperator, MovesOnAfterTheTimeoutWhenBlocked) {
  TeleopSettings s;
  ScriptedTeleoperator op({{0.5, 0.2, 0.3}, {0.4, -0.2, 0.4}}, s, 2);
  for (int i = 0; i < 45 * 11; ++i) op.command({0.3, 0, 0.5}, 1.0 / 45);   // the TCP never moves
  EXPECT_TRUE(op.done());
  EXPECT_EQ(op.waypoints_reached(), 0u);
}

TEST(AdversarialOperator, StaysWithinItsSpeedAndAimsAtObjects) {
  const auto scene = sim::load_scene("laptop_books");
  AdversarialOperator op(scene, 0.4, 1.0, 9);
  int toward_objects = 0;
  for (int i = 0; i < 2000; ++i) {
    const Twist t = op.command({0.3, 0, 0.5}, 1.0 / 45);
    EXPECT_LE(t.linear.norm(), 0.4 + 1e-12);
    EXPECT_LE(t.angular.norm(), 1.0 + 1e-12);
    toward_objects += t.linear.x() > 0.05;
  }
  EXPECT_GT(toward_objects, 500);
}

}  // namespace
}  // namespace semsafe::runner
