// Proof that the 1 kHz path allocates nothing: this executable replaces the global operator new to
// count every C++ allocation, and runs RealtimeLayer::tick through normal tracking, new commands,
// a watchdog stop with its log event, a rearm and a producer fault.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "robot/realtime/realtime_layer.h"

#include "support/counting_new.h"

using semsafe::test::g_allocations;
using semsafe::test::g_counting;

namespace semsafe::robot::realtime {
namespace {

// Counts allocations for its lifetime.
class CountingScope {
 public:
  CountingScope() {
    g_allocations = 0;
    g_counting = true;
  }
  ~CountingScope() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

TEST(RealtimeNoAllocation, TheCounterSeesAnAllocation) {
  CountingScope scope;
  std::vector<int> v(100);  // shows the counter is live: without it the test below could not fail
  EXPECT_GE(scope.count(), 1);
}

TEST(RealtimeNoAllocation, TickAllocatesNothingThroughTrackingStopsRearmAndFaults) {
  RealtimeLayer layer(RealtimeConfig{});
  Joints q = fr3::kReady, dq{}, u{};
  u.fill(0.4);
  long allocations = 0;
  auto run = [&](int samples, bool publish) {
    for (int i = 0; i < samples; ++i) {
      if (publish && i % 22 == 0) layer.publish(u, layer.now_s());  // the filter side, outside the scope
      CountingScope scope;
      const Joints& out = layer.tick(q, dq, 1e-3);
      allocations += scope.count();
      dq = out;
      for (int j = 0; j < 7; ++j) q[j] += out[j] * 1e-3;
    }
  };
  run(500, true);    // first command (logged), ramps, tracking
  run(300, false);   // stale: watchdog stop, log event, braking to rest
  layer.rearm();
  run(10, false);    // rearmed (logged)
  run(300, true);
  layer.publish_fault(StopCause::kFilterException, layer.now_s(), "a message long enough to be truncated, "
                      "a message long enough to be truncated, a message long enough to be truncated");
  run(300, false);   // fault stop with its message
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(layer.stop_cause(), StopCause::kFilterException);
  EXPECT_GE(layer.log().pushed(), 4u);  // the events really went through the ring in the scope
}

}  // namespace
}  // namespace semsafe::robot::realtime
