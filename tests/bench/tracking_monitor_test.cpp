// The tracking monitor in closed loops over the simulated arm: a backend that does not do what it
// is told (a degraded servo) is caught and brought to rest within the FR3 acceleration limit; the
// healthy backend with the same commands never trips it; and in an adversarial episode of the
// issue-19 audit run without the acceleration box (laptop_books, cup of water, seed 2: at step 63
// the certified command jumps by 1.7 rad/s on joint 5, 8x the FR3's acceleration limit, which the
// 12 N m wrist servo cannot follow) no step is reported certified while a barrier is below -0.01: the departure ends in a
// tracking fault and a stop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "bench/runner/episode.h"
#include "core/fr3_spec.h"
#include "filter/tracking_monitor.h"
#include "robot/mujoco_backend.h"
#include "support/test_data.h"

namespace semsafe {
namespace {

using V = filter::TrackingMonitor::Vector7d;

V to_vec(const robot::Joints& a) { return Eigen::Map<const V>(a.data()); }
robot::Joints to_joints(const V& v) {
  robot::Joints a;
  for (int j = 0; j < 7; ++j) a[j] = v[j];
  return a;
}

// A deliberately degraded arm: it executes only `scale` of every joint-velocity command.
class ScalingBackend : public robot::RobotBackend {
 public:
  ScalingBackend(robot::RobotBackend& inner, double scale) : inner_(inner), scale_(scale) {}
  robot::JointState read_state() const override { return inner_.read_state(); }
  void send_velocity(const robot::Joints& dq) override {
    robot::Joints scaled = dq;
    for (double& v : scaled) v *= scale_;
    inner_.send_velocity(scaled);
  }
  void wait_for_tick() override { inner_.wait_for_tick(); }
  double control_period_s() const override { return inner_.control_period_s(); }
  std::string name() const override { return "scaled"; }

 private:
  robot::RobotBackend& inner_;
  double scale_;
};

struct LoopResult {
  int tripped_at = -1;
  double max_command_change = 0.0;   // after the trip, rad/s per tick
  V final_dq = V::Zero();
  int fault_joint = -1;
  double fault_value = 0.0;
};

// The loop of run_episode reduced to its tracking part: a smooth certified joint-velocity
// command (as the filter would send), the monitor judging every tick, the stop after a trip.
LoopResult run_loop(robot::RobotBackend& arm, int steps) {
  filter::TrackingMonitor monitor;
  const double dt = arm.control_period_s();
  const std::vector<double> h = {0.5};   // the barriers stay clear: only the velocity rule can trip
  LoopResult r;
  V u_prev = V::Zero();
  for (int k = 0; k < steps; ++k) {
    const V q = to_vec(arm.read_state().q);
    V u;
    // Joints 1, 5 and 7 at +-0.6 rad/s, +-0.3 rad about the start: clear of the limits, the
    // scene and the arm itself.
    for (int j = 0; j < 7; ++j) u[j] = (j == 0 || j == 4 || j == 6) ? 0.6 * std::sin(2.0 * k * dt) : 0.0;
    const bool fault = monitor.observe(q, h, dt);
    if (fault) {
      if (r.tripped_at < 0) {
        r.tripped_at = k;
        r.fault_joint = monitor.fault_joint() + 1;
        r.fault_value = monitor.fault_value();
      }
      u = monitor.stop_command(dt);
      r.max_command_change = std::max(r.max_command_change, (u - u_prev).cwiseAbs().maxCoeff());
    }
    monitor.sent(u, !fault);
    arm.send_velocity(to_joints(u));
    arm.wait_for_tick();
    u_prev = u;
  }
  r.final_dq = to_vec(arm.read_state().dq);
  return r;
}

struct TrackingLoop : ::testing::Test {
  std::unique_ptr<sim::SimModel> sim = sim::SimModel::build(sim::load_scene("books"), sim::load_held_object("none"));
};

TEST_F(TrackingLoop, TheHealthySimulatedArmNeverTripsTheMonitor) {
  robot::MujocoBackend arm(*sim, robot::BackendConfig{});
  arm.set_tick_diagnostics(true);   // for the failure message
  const LoopResult r = run_loop(arm, 300);
  const auto& d = arm.last_tick();
  EXPECT_EQ(r.tripped_at, -1) << "joint " << r.fault_joint << " error " << r.fault_value << " rad/s; contacts "
                              << d.arm_contacts << " " << d.first_contact;
}

TEST_F(TrackingLoop, AnArmThatDoesAThirdOfWhatItIsToldIsCaughtAndStoppedWithinTheAccelerationLimit) {
  robot::MujocoBackend inner(*sim, robot::BackendConfig{});
  ScalingBackend arm(inner, 0.3);
  const LoopResult r = run_loop(arm, 300);
  ASSERT_GE(r.tripped_at, 0) << "never tripped";
  EXPECT_LT(r.tripped_at, 45) << "caught within a second";
  EXPECT_LE(r.max_command_change, fr3::kDdqMax[0] * inner.control_period_s() + 1e-12);
  EXPECT_LT(r.final_dq.cwiseAbs().maxCoeff(), 1e-2) << "at rest: " << r.final_dq.transpose();
}

// The audited departure, end to end through run_episode.
TEST(TrackingEpisode, NoStepIsCertifiedWhileABarrierIsBelowMinusEpsilonAndTheDepartureEndsInAStop) {
  test::TempDir tmp;
  runner::EpisodeConfig e;
  e.scene = "laptop_books";
  e.held = "cup of water";
  e.operator_kind = "adversarial";
  e.seed = 2;
  e.steps = 300;
  e.filter_settings.acceleration_scale = 0.0;   // the departure needs the command jump
  const auto s = runner::run_episode(e, tmp.file("ep"));
  ASSERT_GT(s.json.at("tracking_faults").get<int>(), 0) << s.json.dump();
  const auto& fault = s.json.at("tracking_fault");
  EXPECT_FALSE(fault.is_null());
  std::ifstream log(tmp.file("ep/steps.jsonl"));
  std::string line;
  int k = 0, fault_steps = 0;
  nlohmann::json last;
  while (std::getline(log, line)) {
    const auto row = nlohmann::json::parse(line);
    const std::string status = row.at("status");
    if (status == "certified") {
      for (const auto& [key, value] : row.items()) {
        if ((key.rfind("h_sem_", 0) == 0 || key.rfind("h_env_", 0) == 0 || key.rfind("h_self_", 0) == 0 ||
             key.rfind("h_lim_", 0) == 0) && value.is_number()) {
          EXPECT_GE(value.get<double>(), -0.01) << "step " << k << " " << key;
        }
      }
    }
    if (k >= fault.at("step").get<int>()) {
      EXPECT_EQ(status, "tracking_fault") << "step " << k << ": latched";
    }
    fault_steps += status == "tracking_fault";
    last = row;
    ++k;
  }
  EXPECT_EQ(fault_steps, s.json.at("tracking_faults").get<int>());
  for (double u : last.at("u_cert")) EXPECT_EQ(u, 0.0);
  for (double v : last.at("dq")) EXPECT_NEAR(v, 0.0, 1e-2);
}

}  // namespace
}  // namespace semsafe
