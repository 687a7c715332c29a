// The safety filter's closed-loop forward invariance still holds when the filter runs at 45 Hz
// behind the 1 kHz real-time layer (ramp interpolation, jerk-limited shaping) instead of driving
// the arm directly: the same adversarial command script as tests/filter/safety, the arm
// integrating the layer's 1 ms output (q += u dt), every barrier checked at every sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "filter/safety/command_script.h"
#include "filter/safety/filter_test_scene.h"
#include "robot/realtime/filter_runner.h"

namespace semsafe::robot::realtime {
namespace {

using namespace semsafe::filter;
using namespace semsafe::filter::testing;

constexpr int kFilterSteps = 1500;  // 33 s at 45 Hz
constexpr double kTolerance = 1e-3;

Joints to_joints(const Vector7d& v) {
  Joints a;
  for (int j = 0; j < 7; ++j) a[j] = v[j];
  return a;
}

Vector7d to_vector7(const Joints& a) { return Eigen::Map<const Vector7d>(a.data()); }

struct Worst {
  KindMinima h{1e300, 1e300, 1e300, 1e300};
  void update(const KindMinima& m) {
    h = {std::min(h.sem, m.sem), std::min(h.env, m.env), std::min(h.self, m.self), std::min(h.lim, m.lim)};
  }
};

TEST(InvarianceBehindTheLayer, FortyFiveHertzFilterBehindTheOneKilohertzLayerKeepsEveryBarrierNonNegative) {
  const FilterSettings settings;
  SafetyFilter filter(settings, laptop_books_scene(settings));
  filter.capture_desired_rotation(start_q());
  SafetyFilter monitor(settings, laptop_books_scene(settings));
  DiffIk ik;
  CommandScript script(42);
  FilterResult result = filter.make_result();
  int safe_stops = 0;

  RealtimeLayer layer(RealtimeConfig{});
  FilterRunner runner(layer, [&](const JointState& s) {
    const Vector7d q = to_vector7(s.q);
    filter.certify(q, script.next(q, ik), result);
    safe_stops += result.status == FilterStatus::kSafeStop;
    return to_joints(result.u_cert);
  });

  Joints q = to_joints(start_q()), dq{};
  Worst worst;
  worst.update(kind_minima(monitor, start_q()));
  ASSERT_GT(min_of(worst.h), 0.0) << "start state must be safe";
  while (runner.evaluations() < static_cast<std::uint64_t>(kFilterSteps)) {
    const Joints& u = layer.tick(q, dq, kSamplePeriodS);
    for (int j = 0; j < 7; ++j) q[j] += u[j] * kSamplePeriodS;
    dq = u;
    worst.update(kind_minima(monitor, to_vector7(q)));
    runner.poll();
  }
  EXPECT_FALSE(layer.stopped()) << stop_cause_name(layer.stop_cause());
  EXPECT_GE(worst.h.sem, -kTolerance);
  EXPECT_GE(worst.h.env, -kTolerance);
  EXPECT_GE(worst.h.self, -kTolerance);
  EXPECT_GE(worst.h.lim, -kTolerance);
  // The script did drive the arm to the boundary, so the check has teeth.
  EXPECT_LT(std::min({worst.h.env, worst.h.self, worst.h.lim}), 0.1);
  std::printf("behind the layer: worst h sem %.3g env %.3g self %.3g lim %.3g; safe stops %d\n", worst.h.sem,
              worst.h.env, worst.h.self, worst.h.lim, safe_stops);
}

}  // namespace
}  // namespace semsafe::robot::realtime
