// The 1 kHz layer with a producer at its own rate, against a kinematic arm (q integrates the
// command): tracking at 45 Hz, limits on every sample, and the watchdog: a stalled producer, a NaN
// or an exception stops the arm, jerk-limited, with that cause logged; the output is never NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "realtime/realtime_test_util.h"
#include "robot/realtime/filter_runner.h"
#include "robot/realtime/realtime_layer.h"

namespace semsafe::robot::realtime {
namespace {

using testing::constant;
using testing::finite_differences;
using testing::kRoundoff;

constexpr double kInf = std::numeric_limits<double>::infinity();

// One control loop: the layer at 1 kHz, the producer polled synchronously after each tick (so the
// run is deterministic), the arm integrating each command over its 1 ms sample.
struct Loop {
  explicit Loop(CommandProducer producer, RealtimeConfig config = {})
      : layer(config), runner(layer, std::move(producer)) {}

  void run(double seconds) {
    const long samples = std::lround(seconds / kSamplePeriodS);
    for (long i = 0; i < samples; ++i) {
      const Joints u = layer.tick(q, dq, kSamplePeriodS);
      out.push_back(u);
      time.push_back(layer.now_s());
      for (int j = 0; j < 7; ++j) q[j] += u[j] * kSamplePeriodS;
      dq = u;
      if (layer.now_s() < stall_at_s) runner.poll();
    }
  }

  std::vector<LogEvent> drain_log() {
    std::vector<LogEvent> events;
    LogEvent e;
    while (layer.log().try_pop(e)) events.push_back(e);
    return events;
  }

  const LogEvent* first_stop(const std::vector<LogEvent>& events) const {
    for (const auto& e : events)
      if (e.kind == LogKind::kStop) return &e;
    return nullptr;
  }

  RealtimeLayer layer;
  FilterRunner runner;
  Joints q = fr3::kReady;
  Joints dq{};
  double stall_at_s = kInf;
  std::vector<Joints> out;
  std::vector<double> time;
};

void expect_within_shaper_limits(const std::vector<Joints>& out, double margin = 0.9) {
  const auto d = finite_differences(out);
  for (int j = 0; j < 7; ++j) {
    EXPECT_LE(d.max_abs_acceleration[j], margin * fr3::kDdqMax[j] * (1 + kRoundoff)) << "joint " << j + 1;
    EXPECT_LE(d.max_abs_jerk[j], margin * fr3::kDddqMax[j] * (1 + kRoundoff)) << "joint " << j + 1;
    EXPECT_LE(d.max_abs_velocity[j], margin * fr3::kDqMax[j] * (1 + kRoundoff)) << "joint " << j + 1;
  }
}

Joints sine_command(double t) {
  Joints u;
  for (int j = 0; j < 7; ++j) u[j] = 0.5 * std::sin(2 * fr3::kPi * 0.5 * t + 0.7 * j);
  return u;
}

TEST(RealtimeLayer, HoldsStillUntilTheFirstCertifiedCommand) {
  Loop loop([](const JointState&) -> Joints { throw std::logic_error("never called"); });
  loop.stall_at_s = 0;  // the producer is never polled
  loop.run(0.2);
  for (const auto& u : loop.out)
    for (double x : u) EXPECT_EQ(x, 0.0);
  EXPECT_FALSE(loop.layer.stopped());  // no command yet is not a stale command
}

TEST(RealtimeLayer, FortyFiveHertzProducerIsTrackedClosely) {
  Loop loop([](const JointState& s) { return sine_command(s.time_s); });
  loop.run(3.0);
  EXPECT_FALSE(loop.layer.stopped());
  EXPECT_NEAR(static_cast<double>(loop.runner.evaluations()), 45.0 * 3.0, 2.0);
  // Zero-order hold at 45 Hz plus a one-period ramp lags by about 1.5 filter periods; the
  // command's slope is at most 0.5 * pi rad/s^2, so the error stays near 0.5 * pi * 1.5 / 45.
  const double lag_bound = 0.5 * fr3::kPi * (1.5 / 45.0 + 2e-3) * 1.1;
  double worst = 0;
  for (std::size_t i = 200; i < loop.out.size(); ++i) {
    const Joints u = sine_command(loop.time[i]);
    for (int j = 0; j < 7; ++j) worst = std::max(worst, std::abs(loop.out[i][j] - u[j]));
  }
  EXPECT_LT(worst, lag_bound);
  EXPECT_GT(worst, 0.0);
  expect_within_shaper_limits(loop.out);
}

TEST(RealtimeLayer, StepInTheCertifiedCommandGivesSamplesWithinJerkAndAccelerationLimits) {
  Loop loop([](const JointState& s) {
    Joints u{};
    if (s.time_s > 0.1) u = {2.62, -2.62, 2.62, -2.62, 5.26, -4.18, 5.26};    // beyond the 0.9 margin
    if (s.time_s > 0.6) u = {-2.62, 2.62, -2.62, 2.62, -5.26, 4.18, -5.26};
    return u;
  });
  loop.q = {0, 0, 0, -1.6, 0, 2.5, 0};  // mid-range, so only the rate limits bind
  loop.run(1.5);
  EXPECT_FALSE(loop.layer.stopped());
  expect_within_shaper_limits(loop.out);
}

TEST(RealtimeLayer, StalledProducerStopsTheArmWithinTheWatchdogBound) {
  RealtimeConfig config;
  config.watchdog_s = 0.05;
  Loop loop([](const JointState&) { return constant(1.0); }, config);
  loop.stall_at_s = 0.5;  // the filter thread hangs: no evaluation after 0.5 s
  loop.run(1.5);
  ASSERT_TRUE(loop.layer.stopped());
  EXPECT_EQ(loop.layer.stop_cause(), StopCause::kStaleCommand);
  const auto events = loop.drain_log();
  const LogEvent* stop = loop.first_stop(events);
  ASSERT_NE(stop, nullptr);
  EXPECT_EQ(stop->cause, StopCause::kStaleCommand);
  // The last evaluation was at the last filter time before 0.5 s; the stop comes one sample after
  // its age first exceeds the bound.
  EXPECT_GT(stop->command_age_s, config.watchdog_s);
  EXPECT_LE(stop->command_age_s, config.watchdog_s + kSamplePeriodS + 1e-9);
  EXPECT_LE(stop->time_s, 0.5 + config.watchdog_s + kSamplePeriodS);
  // From 0.9 rad/s (the margin-limited command) the jerk-limited stop takes about v/a = 0.1 s.
  const std::size_t stop_index = static_cast<std::size_t>(std::lround(stop->time_s / kSamplePeriodS)) - 1;
  const std::size_t rest_index = stop_index + 130;
  ASSERT_LT(rest_index, loop.out.size());
  for (double x : loop.out[rest_index]) EXPECT_EQ(x, 0.0);
  EXPECT_TRUE(loop.layer.stopped_at_rest());
  expect_within_shaper_limits(loop.out);
}

TEST(RealtimeLayer, NonFiniteProducerOutputStopsTheArmWithThatCause) {
  Loop loop([](const JointState& s) {
    Joints u = constant(0.5);
    if (s.time_s > 0.4) u[2] = NAN;
    return u;
  });
  loop.run(1.0);
  EXPECT_EQ(loop.layer.stop_cause(), StopCause::kNonFiniteCommand);
  const LogEvent* stop = nullptr;
  const auto events = loop.drain_log();
  stop = loop.first_stop(events);
  ASSERT_NE(stop, nullptr);
  EXPECT_NE(std::string(stop->message).find("joint 3"), std::string::npos) << stop->message;
  EXPECT_LT(stop->time_s, 0.4 + 1.0 / 45 + 2e-3);  // the first NaN evaluation, plus one sample
  for (const auto& u : loop.out)
    for (double x : u) ASSERT_TRUE(std::isfinite(x));
  for (double x : loop.out.back()) EXPECT_EQ(x, 0.0);
  expect_within_shaper_limits(loop.out);
}

TEST(RealtimeLayer, ProducerExceptionStopsTheArmWithThatCauseAndItsMessage) {
  Loop loop([](const JointState& s) -> Joints {
    if (s.time_s > 0.3) throw std::runtime_error("QP infeasible at step 14");
    return constant(0.5);
  });
  loop.run(0.8);
  EXPECT_EQ(loop.layer.stop_cause(), StopCause::kFilterException);
  EXPECT_GE(loop.runner.failures(), 1u);  // counted by the runner, once per failed evaluation
  const auto events = loop.drain_log();
  const LogEvent* stop = loop.first_stop(events);
  ASSERT_NE(stop, nullptr);
  EXPECT_STREQ(stop->message, "QP infeasible at step 14");
  for (double x : loop.out.back()) EXPECT_EQ(x, 0.0);
}

TEST(RealtimeLayer, NonFiniteMeasuredStateStopsTheArmAndTheOutputStaysFinite) {
  Loop loop([](const JointState&) { return constant(0.5); });
  loop.run(0.3);
  loop.q[4] = NAN;  // a corrupt state sample
  loop.run(0.5);
  EXPECT_EQ(loop.layer.stop_cause(), StopCause::kInvalidState);
  for (const auto& u : loop.out)
    for (double x : u) ASSERT_TRUE(std::isfinite(x));
  for (double x : loop.out.back()) EXPECT_EQ(x, 0.0);
}

TEST(RealtimeLayer, StopIsLatchedUntilRearmedAtRestAndThenNeedsAFreshCommand) {
  bool fail = false;
  Loop loop([&](const JointState&) -> Joints {
    if (fail) throw std::runtime_error("transient");
    return constant(0.3);
  });
  loop.run(0.3);
  fail = true;
  loop.run(0.1);
  fail = false;
  loop.run(0.5);  // good commands again, but the stop holds
  EXPECT_TRUE(loop.layer.stopped());
  for (double x : loop.out.back()) EXPECT_EQ(x, 0.0);
  loop.layer.rearm();
  loop.run(0.5);
  EXPECT_FALSE(loop.layer.stopped());
  EXPECT_NEAR(loop.out.back()[0], 0.3, 1e-9);
  const auto events = loop.drain_log();
  bool rearmed = false;
  for (const auto& e : events) rearmed = rearmed || e.kind == LogKind::kRearmed;
  EXPECT_TRUE(rearmed);
}

TEST(RealtimeLayer, RearmBeforeAStopDoesNotCancelTheNextStop) {
  bool fail = false;
  Loop loop([&](const JointState&) -> Joints {
    if (fail) throw std::runtime_error("late failure");
    return constant(0.3);
  });
  loop.layer.rearm();
  loop.run(0.3);
  fail = true;
  loop.run(0.5);
  EXPECT_TRUE(loop.layer.stopped());
}

TEST(RealtimeLayer, RampReachesANewCommandOneFilterPeriodAfterItArrives) {
  Loop loop([](const JointState& s) { return constant(s.time_s > 0.2 ? 0.02 : 0.0); });
  loop.run(0.4);
  // The command is published at the first filter time after 0.2 s and taken at the next sample.
  const double period = 1.0 / 45;
  std::size_t arrive = 0;
  for (std::size_t i = 0; i < loop.out.size(); ++i)
    if (loop.out[i][0] > 0) {
      arrive = i;
      break;
    }
  ASSERT_GT(arrive, 0u);
  const std::size_t ramp_samples = static_cast<std::size_t>(std::floor(period / kSamplePeriodS));  // 22
  // Midway the output is near half the step (the shaper follows a slow ramp within a sample or so).
  EXPECT_NEAR(loop.out[arrive + ramp_samples / 2][0], 0.01, 0.002);
  EXPECT_LT(loop.out[arrive + ramp_samples - 3][0], 0.02);          // not before the ramp ends
  EXPECT_NEAR(loop.out[arrive + ramp_samples + 1][0], 0.02, 1e-12);  // and exactly there after it
}

TEST(RealtimeLayer, HoldInterpolationReachesASmallStepWithinAFewSamples) {
  RealtimeConfig config;
  config.interpolation = Interpolation::kHold;
  Loop loop([](const JointState& s) { return constant(s.time_s > 0.2 ? 0.02 : 0.0); }, config);
  loop.run(0.4);
  std::size_t arrive = 0;
  for (std::size_t i = 0; i < loop.out.size(); ++i)
    if (loop.out[i][0] > 0) {
      arrive = i;
      break;
    }
  ASSERT_GT(arrive, 0u);
  EXPECT_NEAR(loop.out[arrive + 5][0], 0.02, 1e-9);  // 0.02 rad/s needs ~2 ms at 4500 rad/s^3
}

TEST(RealtimeLayer, VelocityScaleScalesTheCertifiedCommandTowardZero) {
  RealtimeConfig config;
  config.velocity_scale = 0.25;
  Loop loop([](const JointState&) { return constant(0.8); }, config);
  loop.run(0.6);
  for (double x : loop.out.back()) EXPECT_NEAR(x, 0.2, 1e-9);
}

TEST(RealtimeLayer, CommandStampedInTheFutureDoesNotPostponeTheWatchdog) {
  RealtimeConfig config;
  RealtimeLayer layer(config);
  Joints q = fr3::kReady;
  layer.tick(q, {}, kSamplePeriodS);
  layer.publish(constant(0.1), layer.now_s() + 10.0);
  double tripped_at = -1;
  for (int i = 0; i < 200 && tripped_at < 0; ++i) {
    layer.tick(q, {}, kSamplePeriodS);
    if (layer.stopped()) tripped_at = layer.now_s();
  }
  EXPECT_EQ(layer.stop_cause(), StopCause::kStaleCommand);
  EXPECT_NEAR(tripped_at, 0.002 + config.watchdog_s, 1.5e-3);
}

TEST(RealtimeLayer, RequestStopStopsTheArmWithThatCause) {
  Loop loop([](const JointState&) { return constant(0.5); });
  loop.run(0.3);
  loop.layer.request_stop();
  loop.run(0.3);
  EXPECT_EQ(loop.layer.stop_cause(), StopCause::kRequested);
  EXPECT_TRUE(loop.layer.stopped_at_rest());
}

TEST(RealtimeLayer, BadElapsedTimeCountsAsOneSample) {
  RealtimeLayer layer(RealtimeConfig{});
  layer.tick(fr3::kReady, {}, NAN);
  layer.tick(fr3::kReady, {}, -1.0);
  EXPECT_DOUBLE_EQ(layer.now_s(), 2 * kSamplePeriodS);
}

TEST(FilterRunner, DoesNotEvaluateBeforeTheLayerHasAState) {
  RealtimeLayer layer(RealtimeConfig{});
  int calls = 0;
  FilterRunner runner(layer, [&](const JointState&) {
    ++calls;
    return Joints{};
  });
  EXPECT_FALSE(runner.poll());
  layer.tick(fr3::kReady, {}, 0.0);
  EXPECT_TRUE(runner.poll());
  EXPECT_EQ(calls, 1);
}

TEST(RealtimeLayer, LatestStateCarriesTheLayerClock) {
  RealtimeLayer layer(RealtimeConfig{});
  const Joints dq = constant(0.01);
  layer.tick(fr3::kReady, dq, 0.0);
  layer.tick(fr3::kReady, dq, kSamplePeriodS);
  const JointState s = layer.latest_state();
  EXPECT_DOUBLE_EQ(s.time_s, kSamplePeriodS);
  EXPECT_EQ(s.q, fr3::kReady);
  EXPECT_EQ(s.dq, dq);
}

}  // namespace
}  // namespace semsafe::robot::realtime
