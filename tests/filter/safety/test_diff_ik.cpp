// Differential IK: tracks a twist away from singularities, bounded near them, posture in the null space.
#include "filter/diff_ik.h"

#include <gtest/gtest.h>

namespace semsafe::filter {
namespace {

Vector7d ready() { return Eigen::Map<const Vector7d>(fr3::kReady.data()); }

TEST(DiffIk, ProducesTheCommandedTwistAwayFromSingularities) {
  DiffIkSettings s;
  s.posture_gain = 0.0;
  s.damping = 1e-3;
  DiffIk ik(s);
  Vector6d twist;
  twist << 0.1, -0.05, 0.08, 0.2, -0.1, 0.3;
  const Vector7d u = ik.solve(ready(), twist);
  Fr3Kinematics kin;
  kin.update(ready());
  Jacobian6 J;
  kin.tcp_jacobian(J);
  EXPECT_LT((J * u - twist).norm(), 1e-4);
}

TEST(DiffIk, PostureTermDoesNotDisturbTheTwist) {
  DiffIk with_posture;
  DiffIkSettings none;
  none.posture_gain = 0.0;
  DiffIk without(none);
  Vector7d q = ready();
  q[2] = 0.4;   // away from the posture
  Vector6d twist;
  twist << 0.1, 0.0, 0.0, 0.0, 0.0, 0.0;
  Fr3Kinematics kin;
  kin.update(q);
  Jacobian6 J;
  kin.tcp_jacobian(J);
  const Vector7d a = with_posture.solve(q, twist), b = without.solve(q, twist);
  EXPECT_LT((J * a - J * b).norm(), 0.01);
  EXPECT_LT(a[2], b[2]);   // the null-space motion pulls q3 back towards ready's 0
}

TEST(DiffIk, StaysBoundedAtTheStretchedSingularity) {
  DiffIk ik;
  Vector6d twist;
  twist << 1.0, 1.0, 1.0, 0, 0, 0;
  const Vector7d u = ik.solve(Vector7d::Zero(), twist);
  EXPECT_TRUE(u.allFinite());
  EXPECT_LE(u.cwiseAbs().maxCoeff(), ik.settings().max_joint_speed + 1e-12);
}

TEST(DiffIk, NonFiniteInputGivesZero) {
  DiffIk ik;
  Vector6d twist = Vector6d::Zero();
  twist[0] = NAN;
  EXPECT_EQ(ik.solve(ready(), twist), Vector7d::Zero());
}

}  // namespace
}  // namespace semsafe::filter
