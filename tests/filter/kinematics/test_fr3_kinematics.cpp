// Specification of the FR3 forward kinematics: the check values of fr3_facts.md §1.4 and
// Jacobians that agree with finite differences of the forward kinematics.
#include "filter/kinematics/fr3_kinematics.h"

#include <gtest/gtest.h>

#include <random>

namespace semsafe::filter {
namespace {

Vector7d to_vector(const fr3::JointArray& a) { return Eigen::Map<const Vector7d>(a.data()); }

Vector7d random_q(std::mt19937_64& rng) {
  Vector7d q;
  for (int j = 0; j < 7; ++j) q[j] = std::uniform_real_distribution<double>(fr3::kQMin[j], fr3::kQMax[j])(rng);
  return q;
}

// The same chain written as MJCF bodies (facts §1.2: child pos, RotX quat, then the joint about
// local z), an independent parametrisation of the DH table.
Eigen::Isometry3d mjcf_chain_flange(const Vector7d& q) {
  const double h = fr3::kPi / 2;
  const std::array<Eigen::Vector3d, 7> pos = {Eigen::Vector3d(0, 0, 0.333), Eigen::Vector3d(0, 0, 0),
                                              Eigen::Vector3d(0, -0.316, 0), Eigen::Vector3d(0.0825, 0, 0),
                                              Eigen::Vector3d(-0.0825, 0.384, 0), Eigen::Vector3d(0, 0, 0),
                                              Eigen::Vector3d(0.088, 0, 0)};
  const std::array<double, 7> rot_x = {0, -h, h, h, -h, h, h};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) {
    T.translate(pos[i]);
    T.rotate(Eigen::AngleAxisd(rot_x[i], Eigen::Vector3d::UnitX()));
    T.rotate(Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()));
  }
  return T.translate(Eigen::Vector3d(0, 0, 0.107));
}

TEST(Fr3Kinematics, FlangeMatchesTheMjcfBodyChainAtRandomConfigurations) {
  std::mt19937_64 rng(6);
  Fr3Kinematics kin;
  for (int k = 0; k < 50; ++k) {
    const Vector7d q = random_q(rng);
    kin.update(q);
    const Eigen::Isometry3d T = mjcf_chain_flange(q);
    EXPECT_LT((kin.origin(kFrameFlange) - T.translation()).norm(), 1e-12);
    EXPECT_LT((kin.rotation(kFrameFlange) - T.linear()).norm(), 1e-12);
  }
}

TEST(Fr3Kinematics, FlangeAtZeroConfigurationMatchesFactsSheet) {
  Fr3Kinematics kin;
  kin.update(Vector7d::Zero());
  EXPECT_LT((kin.origin(kFrameFlange) - Eigen::Vector3d(0.088, 0, 0.926)).norm(), 1e-6);
  EXPECT_LT((kin.rotation(kFrameFlange) - Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix()).norm(), 1e-6);
  EXPECT_LT((kin.origin(kFrameTcp) - Eigen::Vector3d(0.088, 0, 0.8226)).norm(), 1e-6);
}

TEST(Fr3Kinematics, TcpAtReadyMatchesFactsSheet) {
  Fr3Kinematics kin;
  kin.update(to_vector(fr3::kReady));
  // The sheet rounds to 5 decimals (|error| <= 5e-6 per axis); the exact values follow from the
  // MJCF-chain test above: TCP (0.3068906, 0, 0.4868821).
  EXPECT_LT((kin.origin(kFrameFlange) - Eigen::Vector3d(0.30689, 0, 0.59028)).norm(), 5e-6);
  EXPECT_LT((kin.origin(kFrameTcp) - Eigen::Vector3d(0.30689, 0, 0.48688)).norm(), 5e-6);
  const Eigen::Isometry3d T = mjcf_chain_flange(to_vector(fr3::kReady));
  EXPECT_LT((kin.origin(kFrameTcp) - (T.translation() + 0.1034 * T.linear().col(2))).norm(), 1e-6);
  EXPECT_LT((kin.rotation(kFrameTcp) - Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix()).norm(), 1e-6);
}

TEST(Fr3Kinematics, TcpAtHomeMatchesFactsSheetAndPointsDown) {
  Fr3Kinematics kin;
  kin.update(to_vector(fr3::kHome));
  EXPECT_LT((kin.origin(kFrameFlange) - Eigen::Vector3d(0.5545, 0, 0.6245)).norm(), 1e-4);
  EXPECT_LT((kin.origin(kFrameTcp) - Eigen::Vector3d(0.5545, 0, 0.5211)).norm(), 1e-4);
  EXPECT_NEAR(kin.rotation(kFrameTcp).col(2).z(), -1.0, 1e-4);
}

TEST(Fr3Kinematics, HandIsFlangeRotatedByHandYawAndTcpIsOffsetAlongHandZ) {
  std::mt19937_64 rng(7);
  Fr3Kinematics kin;
  kin.update(random_q(rng));
  const Eigen::Matrix3d expected =
      kin.rotation(kFrameFlange) * Eigen::AngleAxisd(fr3::kHandYaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((kin.rotation(kFrameHand) - expected).norm(), 1e-12);
  EXPECT_LT((kin.origin(kFrameTcp) - kin.origin(kFrameHand) - 0.1034 * kin.rotation(kFrameHand).col(2)).norm(), 1e-12);
}

TEST(Fr3Kinematics, BasePoseTransformsEveryFrame) {
  std::mt19937_64 rng(8);
  const Vector7d q = random_q(rng);
  Fr3Kinematics at_origin;
  at_origin.update(q);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translate(Eigen::Vector3d(0.1, -0.2, 0.75)).rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  Fr3Kinematics moved(base);
  moved.update(q);
  for (int f = 0; f < kNumFrames; ++f) {
    EXPECT_LT((moved.origin(f) - base * at_origin.origin(f)).norm(), 1e-12);
    EXPECT_LT((moved.rotation(f) - base.linear() * at_origin.rotation(f)).norm(), 1e-12);
  }
}

TEST(Fr3Kinematics, PointJacobiansMatchFiniteDifferencesForEveryBodyAndSphere) {
  std::mt19937_64 rng(9);
  Fr3Kinematics kin, probe;
  for (int trial = 0; trial < 20; ++trial) {
    const Vector7d q = random_q(rng);
    kin.update(q);
    for (const fr3::CollisionSphere& s : fr3::kCollisionSpheres) {
      const Eigen::Vector3d local(s.x, s.y, s.z);
      Jacobian3 J;
      kin.point_jacobian(s.body, kin.point(s.body, local), J);
      for (int j = 0; j < 7; ++j) {
        const double h = 1e-6;
        Vector7d qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        probe.update(qp);
        const Eigen::Vector3d xp = probe.point(s.body, local);
        probe.update(qm);
        const Eigen::Vector3d fd = (xp - probe.point(s.body, local)) / (2 * h);
        EXPECT_LT((J.col(j) - fd).norm(), 1e-7) << fr3::body_name(s.body) << " joint " << j;
      }
    }
  }
}

TEST(Fr3Kinematics, TcpJacobianMatchesFiniteDifferencesOfPositionAndRotation) {
  std::mt19937_64 rng(10);
  Fr3Kinematics kin, probe;
  for (int trial = 0; trial < 20; ++trial) {
    const Vector7d q = random_q(rng);
    kin.update(q);
    Jacobian6 J;
    kin.tcp_jacobian(J);
    for (int j = 0; j < 7; ++j) {
      const double h = 1e-6;
      Vector7d qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      probe.update(qp);
      const Eigen::Vector3d xp = probe.origin(kFrameTcp);
      const Eigen::Matrix3d Rp = probe.rotation(kFrameTcp);
      probe.update(qm);
      const Eigen::Vector3d v = (xp - probe.origin(kFrameTcp)) / (2 * h);
      // omega from the world-frame rotation increment Rp Rm' = exp([omega] 2h).
      const Eigen::AngleAxisd d(Rp * probe.rotation(kFrameTcp).transpose());
      const Eigen::Vector3d w = d.axis() * d.angle() / (2 * h);
      EXPECT_LT((J.block<3, 1>(0, j) - v).norm(), 1e-7);
      EXPECT_LT((J.block<3, 1>(3, j) - w).norm(), 1e-6);
    }
  }
}

TEST(Fr3Kinematics, BodiesIgnoreJointsBeyondTheirOwn) {
  Fr3Kinematics kin;
  kin.update(to_vector(fr3::kReady));
  Jacobian3 J;
  kin.point_jacobian(fr3::kLink3, kin.point(fr3::kLink3, Eigen::Vector3d(0.1, 0.1, 0.1)), J);
  EXPECT_EQ(J.rightCols<4>().norm(), 0.0);
  EXPECT_GT(J.leftCols<3>().norm(), 0.0);
  kin.point_jacobian(fr3::kLink0, kin.origin(fr3::kLink0) + Eigen::Vector3d(0.1, 0, 0), J);
  EXPECT_EQ(J.norm(), 0.0);
}

}  // namespace
}  // namespace semsafe::filter
