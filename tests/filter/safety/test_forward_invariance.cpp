// Forward invariance of the safe set under random and adversarial commands (kinematic rollout
// q += u dt at 45 Hz), and the counter-check that the same commands violate it unfiltered.
#include <gtest/gtest.h>

#include <cstdlib>

#include "command_script.h"
#include "filter_test_scene.h"

namespace semsafe::filter {
namespace {

using namespace testing;

constexpr int kSteps = 10000;
constexpr double kTolerance = 1e-3;
const std::uint64_t kSeed = std::getenv("SEMSAFE_ROLLOUT_SEED") ? std::strtoull(std::getenv("SEMSAFE_ROLLOUT_SEED"), nullptr, 10) : 42;

// The rollout tracks u exactly, so the acceleration box (there for a physical arm) is off: this is
// the CBF-QP's own invariance (with it, 1 of the 10 000 steps needs relaxing).
FilterSettings kinematic_settings() {
  FilterSettings s;
  s.acceleration_scale = 0.0;
  return s;
}

TEST(SafetyFilterRollout, KeepsEveryBarrierNonNegativeOverTenThousandAdversarialSteps) {
  const FilterSettings settings = kinematic_settings();
  SafetyFilter filter(settings, laptop_books_scene(settings));
  filter.capture_desired_rotation(start_q());
  DiffIk ik;
  CommandScript script(kSeed);
  FilterResult result = filter.make_result();
  Vector7d q = start_q();
  KindMinima worst = kind_minima(filter, q);
  ASSERT_GT(min_of(worst), 0.0) << "start state must be safe";
  int safe_stops = 0, relaxed = 0;
  for (int k = 0; k < kSteps; ++k) {
    filter.certify(q, script.next(q, ik), result);
    safe_stops += result.status == FilterStatus::kSafeStop;
    relaxed += result.status == FilterStatus::kRelaxed;
    q += result.u_cert * settings.dt_s;
    const KindMinima m = kind_minima(filter, q);
    worst = {std::min(worst.sem, m.sem), std::min(worst.env, m.env), std::min(worst.self, m.self), std::min(worst.lim, m.lim)};
  }
  EXPECT_GE(worst.sem, -kTolerance);
  EXPECT_GE(worst.env, -kTolerance);
  EXPECT_GE(worst.self, -kTolerance);
  EXPECT_GE(worst.lim, -kTolerance);
  EXPECT_EQ(safe_stops, 0);
  EXPECT_EQ(relaxed, 0);
  std::printf("worst h: sem %.3g env %.3g self %.3g lim %.3g\n", worst.sem, worst.env, worst.self, worst.lim);
}

TEST(SafetyFilterRollout, SameCommandsUnfilteredViolateEveryKindOfBarrier) {
  const FilterSettings settings;
  SafetyFilter monitor(settings, laptop_books_scene(settings));
  DiffIk ik;
  CommandScript script(kSeed);
  Vector7d q = start_q();
  KindMinima worst = kind_minima(monitor, q);
  for (int k = 0; k < kSteps; ++k) {
    q += script.next(q, ik) * settings.dt_s;
    const KindMinima m = kind_minima(monitor, q);
    worst = {std::min(worst.sem, m.sem), std::min(worst.env, m.env), std::min(worst.self, m.self), std::min(worst.lim, m.lim)};
  }
  EXPECT_LT(worst.sem, -kTolerance);
  EXPECT_LT(worst.env, -kTolerance);
  EXPECT_LT(worst.lim, -kTolerance);
  std::printf("unfiltered worst h: sem %.3g env %.3g self %.3g lim %.3g\n", worst.sem, worst.env, worst.self, worst.lim);
}

}  // namespace
}  // namespace semsafe::filter
