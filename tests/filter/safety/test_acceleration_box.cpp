// The acceleration box (FilterSettings::acceleration_scale, on by default; issue 19): with it, every
// certified command differs from the previous output by at most scale * fr3::kDdqMax * dt per
// joint, so the arm can execute what was certified; without it the adversarial commands jump by
// far more (the counter-check). Kinematic rollout, as in test_forward_invariance.cpp.
#include <gtest/gtest.h>

#include "command_script.h"
#include "filter_test_scene.h"

namespace semsafe::filter {
namespace {

using namespace testing;

// Largest |u_k - u_{k-1}| / (ddq_max dt) over certified steps, and the worst barrier.
struct Rollout { double max_step_ratio = 0.0; double worst_h = 1e300; };

Rollout roll_out(double acceleration_scale, int steps) {
  FilterSettings settings;
  settings.acceleration_scale = acceleration_scale;
  SafetyFilter filter(settings, laptop_books_scene(settings));
  filter.capture_desired_rotation(start_q());
  DiffIk ik;
  CommandScript script(42);
  FilterResult result = filter.make_result();
  Vector7d q = start_q(), u_prev = Vector7d::Zero();
  Rollout r;
  for (int k = 0; k < steps; ++k) {
    filter.certify(q, script.next(q, ik), result);
    if (result.status == FilterStatus::kCertified)
      for (int j = 0; j < 7; ++j)
        r.max_step_ratio = std::max(r.max_step_ratio, std::abs(result.u_cert[j] - u_prev[j]) / (fr3::kDdqMax[j] * settings.dt_s));
    u_prev = result.u_cert;
    q += result.u_cert * settings.dt_s;
    const KindMinima m = kind_minima(filter, q);
    r.worst_h = std::min({r.worst_h, m.sem, m.env, m.self, m.lim});
  }
  return r;
}

TEST(AccelerationBox, CertifiedCommandsChangeWithinTheFr3AccelerationLimitAndStaySafe) {
  const Rollout r = roll_out(1.0, 3000);
  EXPECT_LE(r.max_step_ratio, 1.0 + 1e-6);
  EXPECT_GE(r.worst_h, -1e-3);
}

TEST(AccelerationBox, WithoutItTheSameCommandsJumpFarBeyondTheLimit) {
  EXPECT_GT(roll_out(0.0, 3000).max_step_ratio, 3.0);
}

TEST(AccelerationBox, AScaleOutsideZeroToOneIsASettingsError) {
  FilterSettings s;
  s.acceleration_scale = 1.5;
  EXPECT_THROW(s.validate(), SettingsError);
  s.acceleration_scale = -0.1;
  EXPECT_THROW(s.validate(), SettingsError);
}

}  // namespace
}  // namespace semsafe::filter
