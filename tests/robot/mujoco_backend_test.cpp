// The simulated FR3 behind the backend interface: velocity tracking, control period, bad commands.
#include <gtest/gtest.h>

#include <cmath>

#include "core/fr3_spec.h"
#include "robot/mujoco_backend.h"

namespace semsafe::robot {
namespace {

struct Backend : ::testing::Test {
  std::unique_ptr<sim::SimModel> sim = sim::SimModel::build(sim::load_scene("books"), sim::load_held_object("none"));
};

TEST_F(Backend, DefaultControlRateIsTheFortyFiveHertzOfThePaper) {
  MujocoBackend b(*sim, BackendConfig{});
  EXPECT_EQ(b.steps_per_tick(), 22);            // round(1000 / 45)
  EXPECT_NEAR(b.control_period_s(), 0.022, 1e-12);
  EXPECT_NEAR(b.model()->opt.timestep, 1e-3, 1e-15);
}

TEST_F(Backend, ControlRateIsConfigurable) {
  BackendConfig c;
  c.control_rate_hz = 1000;
  MujocoBackend b(*sim, c);
  EXPECT_EQ(b.steps_per_tick(), 1);
}

TEST_F(Backend, StartsAtTheReadyPoseAtRest) {
  MujocoBackend b(*sim, BackendConfig{});
  const auto s = b.read_state();
  for (int j = 0; j < 7; ++j) {
    EXPECT_NEAR(s.q[j], fr3::kReady[j], 1e-9);
    EXPECT_EQ(s.dq[j], 0.0);
  }
}

TEST_F(Backend, TracksAConstantJointVelocityCommand) {
  MujocoBackend b(*sim, BackendConfig{});
  const Joints u = {0.2, -0.15, 0.1, 0.2, -0.3, 0.25, 0.4};
  const auto start = b.read_state();
  b.send_velocity(u);
  for (int i = 0; i < 45; ++i) b.wait_for_tick();   // 1 s
  const auto s = b.read_state();
  for (int j = 0; j < 7; ++j) {
    EXPECT_NEAR(s.dq[j], u[j], 0.05 * std::abs(u[j]) + 1e-3) << "joint " << j + 1;
    // Position follows the integral of the command up to the servo's small lag.
    EXPECT_NEAR(s.q[j] - start.q[j], u[j] * s.time_s, 0.1 * std::abs(u[j]) * s.time_s + 5e-3) << "joint " << j + 1;
  }
}

TEST_F(Backend, ZeroCommandKeepsTheArmStill) {
  MujocoBackend b(*sim, BackendConfig{});
  const auto start = b.read_state();
  for (int i = 0; i < 90; ++i) b.wait_for_tick();
  const auto s = b.read_state();
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(s.q[j], start.q[j], 1e-3);
}

TEST_F(Backend, NonFiniteCommandIsRejectedAndThePreviousOneKept) {
  MujocoBackend b(*sim, BackendConfig{});
  b.send_velocity({0.1, 0, 0, 0, 0, 0, 0});
  EXPECT_THROW(b.send_velocity({NAN, 0, 0, 0, 0, 0, 0}), std::invalid_argument);
  for (int i = 0; i < 20; ++i) b.wait_for_tick();
  EXPECT_NEAR(b.read_state().dq[0], 0.1, 0.01);
}

TEST_F(Backend, AnUnknownInitialPoseIsAConfigurationError) {
  BackendConfig c;
  c.initial_pose = "dance";
  EXPECT_THROW(MujocoBackend(*sim, c), ConfigError);
}

}  // namespace
}  // namespace semsafe::robot
