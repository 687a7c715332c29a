// Behavioural semantics of the filter: caution slows the approach to an envelope (the measured
// -dh/dt stays below alpha_c(h)), and constrained rotation reduces the TCP angular speed.
#include <gtest/gtest.h>

#include <random>

#include "filter_test_scene.h"

namespace semsafe::filter {
namespace {

using namespace testing;

context::SemanticContext with_caution(bool caution) {
  context::SemanticContext c = cup_of_water_context();
  c.rotation = context::Rotation::kFree;
  c.caution = {{"laptop", caution}};
  return c;
}

struct Approach { std::vector<double> h; };

// Drives the TCP straight at the laptop column for n steps and records h_sem_laptop_above.
Approach approach_laptop_column(const FilterSettings& s, bool caution, int n) {
  // The scene's envelopes carry the caution flag of the cup-of-water context; rebuild the flag.
  FilterScene scene = laptop_books_scene(s, with_caution(caution));
  for (SemanticEnvelopeSpec& e : scene.semantic) e.alpha = caution ? s.alpha_sem.with_weight(s.caution_weight) : s.alpha_sem;
  SafetyFilter filter(s, scene);
  DiffIk ik;
  Approach a;
  Vector7d q = start_q();
  for (int k = 0; k < n; ++k) {
    a.h.push_back(group_value(filter, q, "h_sem_laptop_above"));
    Vector6d twist = Vector6d::Zero();
    twist.head<3>() = 0.3 * (Eigen::Vector3d(0.5, -0.2, 0.49) - tcp_position(q)).normalized();
    q += filter.certify(q, ik.solve(q, twist)).u_cert * s.dt_s;
  }
  return a;
}

TEST(SafetyFilterCaution, MeasuredApproachRateStaysBelowTheCautiousClassK) {
  const FilterSettings s;
  const Approach a = approach_laptop_column(s, true, 400);
  const ClassK alpha_c = s.alpha_sem.with_weight(s.caution_weight);
  int approaching = 0;
  for (std::size_t k = 0; k + 1 < a.h.size(); ++k) {
    const double rate = (a.h[k] - a.h[k + 1]) / s.dt_s;   // -dh/dt
    if (rate <= 0.0) continue;
    ++approaching;
    EXPECT_LE(rate, alpha_c(a.h[k]) * 1.02 + 1e-6) << "step " << k << " h " << a.h[k];
  }
  EXPECT_GT(approaching, 100);
  EXPECT_GT(a.h.back(), 0.0);
}

TEST(SafetyFilterCaution, CautionMakesTheApproachSlower) {
  const FilterSettings s;
  const Approach careful = approach_laptop_column(s, true, 200);
  const Approach normal = approach_laptop_column(s, false, 200);
  // Same start, same commands: the cautious run is farther from the boundary at every later step.
  for (int k : {50, 100, 199}) EXPECT_GT(careful.h[k], normal.h[k]) << "step " << k;
  EXPECT_GT(careful.h[199], 1.5 * normal.h[199]);
}

// Median TCP angular speed (rad/s) over a rollout of random twists with rotation.
double median_angular_speed(bool constrained) {
  const FilterSettings s;
  context::SemanticContext c = cup_of_water_context();
  c.rotation = constrained ? context::Rotation::kConstrained : context::Rotation::kFree;
  SafetyFilter filter(s, laptop_books_scene(s, c));
  filter.capture_desired_rotation(start_q());
  DiffIk ik;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  Vector7d q = start_q();
  Vector6d twist = Vector6d::Zero();
  std::vector<double> speeds;
  Fr3Kinematics kin;
  Jacobian3 Jo;
  for (int k = 0; k < 900; ++k) {
    if (k % 45 == 0) {
      twist << 0.1 * n(rng), 0.1 * n(rng), 0.05 * n(rng), 0.6 * n(rng), 0.6 * n(rng), 0.6 * n(rng);
      // Keep the random walk near the start: pull back towards it.
      twist.head<3>() += 0.5 * (tcp_position(start_q()) - tcp_position(q));
    }
    const Vector7d u = filter.certify(q, ik.solve(q, twist)).u_cert;
    kin.update(q);
    kin.angular_jacobian(kFrameTcp, Jo);
    speeds.push_back((Jo * u).norm());
    q += u * s.dt_s;
  }
  std::nth_element(speeds.begin(), speeds.begin() + speeds.size() / 2, speeds.end());
  return speeds[speeds.size() / 2];
}

TEST(SafetyFilterRotation, ConstrainedRotationGivesClearlyLowerAngularSpeed) {
  const double free = median_angular_speed(false);
  const double constrained = median_angular_speed(true);
  std::printf("median TCP angular speed: free %.3f rad/s, constrained %.3f rad/s\n", free, constrained);
  EXPECT_GT(free, 0.3);
  EXPECT_LT(constrained, 0.5 * free);
}

TEST(SafetyFilterRotation, RotationCostPullsBackTowardsTheGraspOrientation) {
  const FilterSettings s;
  SafetyFilter filter(s, laptop_books_scene(s));   // cup of water: constrained rotation
  Vector7d q = start_q();
  filter.capture_desired_rotation(q);
  q[6] += 0.3;   // the TCP turned 0.3 rad about its axis since the grasp
  const Vector7d u = filter.certify(q, Vector7d::Zero()).u_cert;
  EXPECT_LT(u[6], -0.1);   // turning back
}

}  // namespace
}  // namespace semsafe::filter
