// Backend selection by configuration: `backend: mujoco` now, `backend: franka` on the real robot.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "robot/backend_config.h"
#include "sim/sim_model.h"

namespace semsafe::robot {
namespace {

std::string error_of(const nlohmann::json& j) {
  try {
    parse_backend_config(j, "run.json robot");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(BackendConfig, DefaultsAreMujocoAtFortyFiveHertzOverOneKilohertzPhysics) {
  const auto c = parse_backend_config(nlohmann::json::object(), "robot");
  EXPECT_EQ(c.backend, "mujoco");
  EXPECT_EQ(c.control_rate_hz, 45.0);
  EXPECT_EQ(c.physics_rate_hz, 1000.0);
}

TEST(BackendConfig, ReadsEveryField) {
  const auto c = parse_backend_config({{"backend", "mujoco"}, {"control_rate_hz", 100}, {"physics_rate_hz", 2000},
                                       {"initial_pose", "home"}, {"gravity_compensation", false}},
                                      "robot");
  EXPECT_EQ(c.control_rate_hz, 100.0);
  EXPECT_EQ(c.physics_rate_hz, 2000.0);
  EXPECT_EQ(c.initial_pose, "home");
  EXPECT_FALSE(c.gravity_compensation);
}

TEST(BackendConfig, UnknownBackendIsNamed) {
  EXPECT_NE(error_of({{"backend", "gazebo"}}).find("unknown backend 'gazebo'"), std::string::npos);
}

TEST(BackendConfig, FrankaWithoutRobotIpIsAnError) {
  EXPECT_NE(error_of({{"backend", "franka"}}).find("needs 'robot_ip'"), std::string::npos);
}

TEST(BackendConfig, NonPositiveRateIsAnErrorNamingTheField) {
  const auto msg = error_of({{"control_rate_hz", -3}});
  EXPECT_NE(msg.find("run.json robot"), std::string::npos) << msg;
  EXPECT_NE(msg.find("control_rate_hz"), std::string::npos) << msg;
}

TEST(BackendConfig, ControlFasterThanPhysicsIsAnError) {
  EXPECT_NE(error_of({{"control_rate_hz", 2000}}).find("exceeds"), std::string::npos);
}

#ifndef SEMSAFE_HAVE_LIBFRANKA   // with libfranka this would try to connect to the robot
TEST(BackendConfig, UnknownKeysAreRefusedWithTheClosestKnownKey) {
  EXPECT_EQ(error_of({{"physics_rate", 1000}}),
            "run.json robot: unknown key 'physics_rate' (did you mean 'physics_rate_hz'?)");
  EXPECT_EQ(error_of({{"realtime", {{"watchdog", 0.05}}}}),
            "run.json robot realtime: unknown key 'watchdog' (did you mean 'watchdog_s'?)");
  EXPECT_EQ(error_of({{"franka", {{"colision", nlohmann::json::object()}}}}),
            "run.json robot franka: unknown key 'colision' (did you mean 'collision'?)");
}

TEST(BackendFactory, FrankaIsRefusedClearlyInABuildWithoutLibfranka) {
  BackendConfig c;
  c.backend = "franka";
  c.robot_ip = "172.16.0.2";
  try {
    make_backend(c, nullptr);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("libfranka"), std::string::npos);
  }
}
#endif

TEST(BackendFactory, MujocoBackendIsMadeFromTheScene) {
  const auto sim = sim::SimModel::build(sim::load_scene("books"), sim::load_held_object("none"));
  const auto b = make_backend(BackendConfig{}, sim.get());
  EXPECT_EQ(b->name(), "mujoco");
}

}  // namespace
}  // namespace semsafe::robot
