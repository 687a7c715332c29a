// The real-time layer over MuJoCo ticking at 1 kHz, behind the same tick-based interface as the
// franka backend: a 45 Hz caller is tracked, and a stalled caller brings the simulated arm to rest
// within the deceleration limits.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

#include "realtime/realtime_test_util.h"
#include "robot/mujoco_backend.h"
#include "robot/realtime/shaped_backend.h"

namespace semsafe::robot::realtime {
namespace {

struct ShapedMujoco : ::testing::Test {
  std::unique_ptr<sim::SimModel> sim = sim::SimModel::build(sim::load_scene("books"), sim::load_held_object("none"));

  std::unique_ptr<ShapedBackend> make(RealtimeConfig config = {}) {
    BackendConfig inner;
    inner.control_rate_hz = 1000;
    return std::make_unique<ShapedBackend>(std::make_unique<MujocoBackend>(*sim, inner), config);
  }
};

const Joints kCommand = {0.3, -0.2, 0.25, 0.3, -0.4, 0.35, 0.5};

TEST_F(ShapedMujoco, RequiresAOneKilohertzInnerBackend) {
  EXPECT_THROW(ShapedBackend(std::make_unique<MujocoBackend>(*sim, BackendConfig{}), RealtimeConfig{}), ConfigError);
}

TEST_F(ShapedMujoco, TicksAtTheFilterRateOnTheLayerClock) {
  auto b = make();
  EXPECT_NEAR(b->control_period_s(), 1.0 / 45, 1e-12);
  for (int i = 0; i < 45; ++i) b->wait_for_tick();
  EXPECT_NEAR(b->read_state().time_s, 1.0, 0.5e-3);
  EXPECT_EQ(b->name(), "mujoco+realtime");
}

TEST_F(ShapedMujoco, FortyFiveHertzCallerIsTrackedBySimulatedArm) {
  auto b = make();
  for (int i = 0; i < 45; ++i) {
    b->read_state();
    b->send_velocity(kCommand);
    b->wait_for_tick();
  }
  const JointState s = b->read_state();
  EXPECT_FALSE(b->layer().stopped());
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(s.dq[j], kCommand[j], 0.05 * std::abs(kCommand[j]) + 2e-3) << "joint " << j + 1;
}

TEST_F(ShapedMujoco, StalledCallerBringsTheSimulatedArmToRestWithinTheDecelerationLimits) {
  auto b = make();
  for (int i = 0; i < 30; ++i) {
    b->read_state();
    b->send_velocity(kCommand);
    b->wait_for_tick();
  }
  // The filter stalls: samples keep running, no command arrives.
  std::vector<Joints> commanded, measured;
  for (int i = 0; i < 600; ++i) {
    b->run_sample();
    commanded.push_back(b->layer().shaper().velocity());
    measured.push_back(b->inner().read_state().dq);
  }
  EXPECT_EQ(b->layer().stop_cause(), StopCause::kStaleCommand);
  EXPECT_TRUE(b->layer().stopped_at_rest());
  const auto cmd = testing::finite_differences(commanded, kCommand);
  for (int j = 0; j < 7; ++j) {
    EXPECT_LE(cmd.max_abs_acceleration[j], 0.9 * fr3::kDdqMax[j] * (1 + testing::kRoundoff)) << "joint " << j + 1;
    EXPECT_LE(cmd.max_abs_jerk[j], 0.9 * fr3::kDddqMax[j] * (1 + testing::kRoundoff)) << "joint " << j + 1;
  }
  // The simulated arm follows the commanded stop and settles to rest.
  for (int j = 0; j < 7; ++j) {
    double worst = 0;
    for (std::size_t i = 1; i < measured.size(); ++i)
      worst = std::max(worst, std::abs(measured[i][j] - measured[i - 1][j]) / kSamplePeriodS);
    // The MuJoCo servo (PD plus feed-forward, coupled joints) overshoots the commanded 9 rad/s^2 by
    // up to ~20 % (10.8 rad/s^2 seen on joint 4); the FR3 checks its limits on the commanded signal.
    EXPECT_LE(worst, 1.25 * 0.9 * fr3::kDdqMax[j]) << "joint " << j + 1;
    EXPECT_LT(std::abs(measured.back()[j]), 1e-3) << "joint " << j + 1;
  }
}

TEST_F(ShapedMujoco, NonFiniteCommandIsRefusedAndStopsTheArm) {
  auto b = make();
  b->read_state();
  b->send_velocity(kCommand);
  b->wait_for_tick();
  b->read_state();
  EXPECT_THROW(b->send_velocity({0, NAN, 0, 0, 0, 0, 0}), std::invalid_argument);
  for (int i = 0; i < 20; ++i) b->wait_for_tick();
  EXPECT_EQ(b->layer().stop_cause(), StopCause::kNonFiniteCommand);
  for (double v : b->read_state().dq) EXPECT_LT(std::abs(v), 1e-3);
}

TEST_F(ShapedMujoco, MakeBackendWrapsMujocoWhenTheRealtimeLayerIsEnabled) {
  const auto c = parse_backend_config({{"realtime", {{"enabled", true}}}}, "robot");
  const auto b = make_backend(c, sim.get());
  EXPECT_EQ(b->name(), "mujoco+realtime");
  EXPECT_NEAR(b->control_period_s(), 1.0 / 45, 1e-12);
}

}  // namespace
}  // namespace semsafe::robot::realtime
