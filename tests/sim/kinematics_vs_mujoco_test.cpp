// The filter's analytic FR3 kinematics and the MJCF model agree: same TCP pose, same link frames
// and the same TCP Jacobian as MuJoCo's, at random joint configurations.
#include <gtest/gtest.h>

#include <random>

#include "core/fr3_spec.h"
#include "filter/kinematics/fr3_kinematics.h"
#include "sim/sim_model.h"

namespace semsafe {
namespace {

struct KinematicsVsMujoco : ::testing::Test {
  std::unique_ptr<sim::SimModel> sim = sim::SimModel::load_file(sim::models_dir() + "/fr3.xml");
  const mjModel* m = sim->model();
  mjData* d = mj_makeData(m);
  filter::Fr3Kinematics kin;
  ~KinematicsVsMujoco() override { mj_deleteData(d); }

  filter::Vector7d random_q(std::mt19937_64& rng) {
    filter::Vector7d q;
    for (int j = 0; j < 7; ++j) q[j] = std::uniform_real_distribution<double>(fr3::kQMin[j], fr3::kQMax[j])(rng);
    return q;
  }
  void set(const filter::Vector7d& q) {
    for (int j = 0; j < 7; ++j) d->qpos[sim->arm_qpos(j)] = q[j];
    mj_forward(m, d);
    kin.update(q);
  }
};

TEST_F(KinematicsVsMujoco, TcpPoseAgreesAtRandomConfigurations) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 200; ++i) {
    set(random_q(rng));
    const Eigen::Map<const Eigen::Vector3d> p(d->site_xpos + 3 * sim->tcp_site());
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->site_xmat + 9 * sim->tcp_site());
    EXPECT_LT((kin.origin(filter::kFrameTcp) - p).norm(), 1e-9);
    EXPECT_LT((kin.rotation(filter::kFrameTcp) - R).norm(), 1e-9);
  }
}

TEST_F(KinematicsVsMujoco, LinkFramesAgree) {
  std::mt19937_64 rng(12);
  set(random_q(rng));
  for (int b = fr3::kLink0; b <= fr3::kHand; ++b) {
    const int id = mj_name2id(m, mjOBJ_BODY, fr3::body_name(b));
    ASSERT_GE(id, 0) << fr3::body_name(b);
    const Eigen::Map<const Eigen::Vector3d> p(d->xpos + 3 * id);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * id);
    EXPECT_LT((kin.origin(b) - p).norm(), 1e-9) << fr3::body_name(b);
    EXPECT_LT((kin.rotation(b) - R).norm(), 1e-9) << fr3::body_name(b);
  }
}

TEST_F(KinematicsVsMujoco, TcpJacobianAgreesWithMjJacSite) {
  std::mt19937_64 rng(13);
  std::vector<mjtNum> jacp(3 * m->nv), jacr(3 * m->nv);
  for (int i = 0; i < 50; ++i) {
    set(random_q(rng));
    mj_jacSite(m, d, jacp.data(), jacr.data(), sim->tcp_site());
    filter::Jacobian6 J;
    kin.tcp_jacobian(J);
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < 7; ++j) {
        EXPECT_NEAR(J(r, j), jacp[r * m->nv + sim->arm_dof(j)], 1e-9);
        EXPECT_NEAR(J(3 + r, j), jacr[r * m->nv + sim->arm_dof(j)], 1e-9);
      }
  }
}

}  // namespace
}  // namespace semsafe
