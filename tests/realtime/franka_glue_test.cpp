// The libfranka glue without a robot: the control callback fed with hand-made franka::RobotState
// packets, and the backend's refusal of a bad configuration before it connects to anything.
#include <gtest/gtest.h>

#include <cmath>

#include "robot/franka/franka_backend.h"
#include "robot/franka/franka_control.h"

namespace semsafe::robot {
namespace {

::franka::RobotState packet(const Joints& q, const Joints& dq, const Joints& dq_d = {}) {
  ::franka::RobotState s;
  s.q = q;
  s.dq = dq;
  s.dq_d = dq_d;
  return s;
}

Joints constant(double x) {
  Joints v;
  v.fill(x);
  return v;
}

TEST(FrankaGlue, JointStateCopiesQAndDqAndTakesTheLayerClock) {
  const Joints dq = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  const JointState s = franka_glue::joint_state_from(packet(fr3::kReady, dq), 1.5);
  EXPECT_EQ(s.q, fr3::kReady);
  EXPECT_EQ(s.dq, dq);
  EXPECT_EQ(s.time_s, 1.5);
}

TEST(FrankaGlue, FirstSampleContinuesFromTheRobotsLastCommandedVelocity) {
  realtime::RealtimeLayer layer(realtime::RealtimeConfig{});
  franka_glue::ControlCallback callback(layer);
  const auto out = callback(packet(fr3::kReady, constant(0.1), constant(0.1)), ::franka::Duration(0));
  // No certified command yet, so the layer brakes, but by at most one jerk-limited step.
  const double one_step = 0.9 * fr3::kDddqMax[0] * 1e-3 * 1e-3;
  for (double v : out.dq) EXPECT_NEAR(v, 0.1, one_step + 1e-12);
  EXPECT_FALSE(out.motion_finished);
}

TEST(FrankaGlue, CertifiedCommandReachesTheRobotThroughTheCallback) {
  realtime::RealtimeLayer layer(realtime::RealtimeConfig{});
  franka_glue::ControlCallback callback(layer);
  Joints q = fr3::kReady, dq{};
  ::franka::JointVelocities out(Joints{});
  for (int i = 0; i < 500; ++i) {
    if (i % 22 == 0) layer.publish(constant(0.2), layer.now_s());
    out = callback(packet(q, dq, dq), ::franka::Duration(i == 0 ? 0 : 1));
    dq = out.dq;
  }
  for (double v : out.dq) EXPECT_NEAR(v, 0.2, 1e-12);
}

TEST(FrankaGlue, MotionFinishesOnlyOnceTheArmIsAtRestAfterAFinishRequest) {
  realtime::RealtimeLayer layer(realtime::RealtimeConfig{});
  franka_glue::ControlCallback callback(layer);
  Joints dq{};
  for (int i = 0; i < 300; ++i) {
    layer.publish(constant(0.5), layer.now_s());
    dq = callback(packet(fr3::kReady, dq, dq), ::franka::Duration(1)).dq;
  }
  callback.request_finish();
  int samples = 0, zero_samples_unfinished = 0;
  ::franka::JointVelocities out(dq);
  do {
    out = callback(packet(fr3::kReady, dq, dq), ::franka::Duration(1));
    double speed = 0;
    for (double v : out.dq) speed = std::max(speed, std::abs(v));
    if (!out.motion_finished && speed == 0) ++zero_samples_unfinished;
    dq = out.dq;
  } while (!out.motion_finished && ++samples < 2000);
  // Zero velocity is reached one sample before zero acceleration: that sample does not finish yet.
  EXPECT_LE(zero_samples_unfinished, 1);
  ASSERT_TRUE(out.motion_finished);
  for (double v : out.dq) EXPECT_EQ(v, 0.0);  // libfranka requires a zero final velocity
  EXPECT_GT(samples, 40);                      // 0.45 rad/s at 9 rad/s^2 takes ~50 ms
  EXPECT_EQ(layer.stop_cause(), realtime::StopCause::kRequested);
}

TEST(FrankaGlue, LostPacketsAdvanceTheClockButNotTheSizeOfAStep) {
  realtime::RealtimeLayer layer(realtime::RealtimeConfig{});
  franka_glue::ControlCallback callback(layer);
  callback(packet(fr3::kReady, {}), ::franka::Duration(0));
  layer.publish(constant(1.0), layer.now_s());
  const auto out = callback(packet(fr3::kReady, {}), ::franka::Duration(3));
  EXPECT_DOUBLE_EQ(layer.now_s(), 3e-3);
  for (double v : out.dq) EXPECT_LE(std::abs(v), 0.9 * fr3::kDddqMax[0] * 1e-6 + 1e-12);
}

TEST(FrankaBackend, BadConfigurationIsRefusedBeforeConnecting) {
  BackendConfig c;
  c.backend = "franka";
  c.robot_ip = "";  // nothing to connect to: must fail on the configuration, not the network
  EXPECT_THROW(FrankaBackend{c}, ConfigError);
  c.robot_ip = "192.0.2.1";  // TEST-NET-1: never reached, the watchdog check comes first
  c.realtime.watchdog_s = 0.0;
  EXPECT_THROW(FrankaBackend{c}, ConfigError);
}

}  // namespace
}  // namespace semsafe::robot
