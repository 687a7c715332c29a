// The filter in its own thread beside a wall-clock 1 kHz loop (the real-robot arrangement): it runs
// at its configured rate, and when it hangs or throws the layer stops the arm with that cause.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "robot/realtime/filter_runner.h"

namespace semsafe::robot::realtime {
namespace {

using Clock = std::chrono::steady_clock;

// Runs the layer for `seconds` of wall time, ticking every millisecond with the real elapsed time
// (as libfranka's period), the arm integrating the command.
void run_wall_clock_loop(RealtimeLayer& layer, double seconds) {
  Joints q = fr3::kReady, dq{};
  const auto start = Clock::now();
  auto last = start;
  auto next = start;
  while (Clock::now() - start < std::chrono::duration<double>(seconds)) {
    next += std::chrono::microseconds(1000);
    std::this_thread::sleep_until(next);
    const auto now = Clock::now();
    const Joints& u = layer.tick(q, dq, std::chrono::duration<double>(now - last).count());
    last = now;
    for (int j = 0; j < 7; ++j) q[j] += u[j] * kSamplePeriodS;
    dq = u;
  }
}

TEST(FilterRunnerThread, EvaluatesAtAboutItsRateBesideTheLoop) {
  RealtimeConfig config;
  config.filter_rate_hz = 100;
  config.watchdog_s = 0.5;  // generous: this test is about the rate, not the watchdog
  RealtimeLayer layer(config);
  FilterRunner runner(layer, [](const JointState&) { return Joints{}; });
  runner.start();
  run_wall_clock_loop(layer, 0.5);
  runner.stop();
  // 50 evaluations in 0.5 s; a loaded machine may lose some, never gain.
  EXPECT_LE(runner.evaluations(), 52u);
  EXPECT_GE(runner.evaluations(), 20u);
}

TEST(FilterRunnerThread, HungFilterThreadStopsTheArmOnceItsCommandIsOlderThanTheBound) {
  RealtimeConfig config;
  config.watchdog_s = 0.1;
  RealtimeLayer layer(config);
  std::atomic<bool> hang{false}, release{false};
  std::atomic<double> last_good_stamp{0.0};
  FilterRunner runner(layer, [&](const JointState& s) {
    Joints u{};
    if (hang.load()) {
      while (!release.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      return u;  // after the test: the layer has long stopped
    }
    last_good_stamp.store(s.time_s);
    u[0] = 0.3;
    return u;
  });
  runner.start();
  std::thread trigger([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    hang.store(true);
  });
  run_wall_clock_loop(layer, 0.8);
  release.store(true);
  trigger.join();
  runner.stop();
  EXPECT_EQ(layer.stop_cause(), StopCause::kStaleCommand);
  LogEvent e, stop;
  bool found = false;
  while (layer.log().try_pop(e))
    if (e.kind == LogKind::kStop && !found) stop = e, found = true;
  ASSERT_TRUE(found);
  // The age at the stop is just over the bound (one late tick on a loaded machine at most).
  EXPECT_GT(stop.command_age_s, config.watchdog_s);
  EXPECT_LT(stop.command_age_s, config.watchdog_s + 0.02);
  EXPECT_GT(stop.time_s, last_good_stamp.load() + config.watchdog_s);
  EXPECT_TRUE(layer.stopped_at_rest());
}

TEST(FilterRunnerThread, ThrowingFilterThreadStopsTheArmWithTheException) {
  RealtimeLayer layer(RealtimeConfig{});
  FilterRunner runner(layer, [](const JointState& s) -> Joints {
    if (s.time_s > 0.1) throw std::runtime_error("barrier evaluation failed");
    return Joints{};
  });
  runner.start();
  run_wall_clock_loop(layer, 0.4);
  runner.stop();
  EXPECT_EQ(layer.stop_cause(), StopCause::kFilterException);
  EXPECT_GE(runner.failures(), 1u);
}

}  // namespace
}  // namespace semsafe::robot::realtime
