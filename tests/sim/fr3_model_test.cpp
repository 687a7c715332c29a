// The FR3 MJCF against the facts sheet: kinematics, limits, servos, contact filtering.
#include <gtest/gtest.h>

#include <cmath>

#include "core/fr3_spec.h"
#include "robot/mujoco_backend.h"
#include "sim/sim_model.h"

namespace semsafe::sim {
namespace {

struct Fr3 : ::testing::Test {
  std::unique_ptr<SimModel> sim = SimModel::load_file(models_dir() + "/fr3.xml");
  const mjModel* m = sim->model();
  mjData* d = mj_makeData(m);
  ~Fr3() override { mj_deleteData(d); }

  Eigen::Vector3d site(const char* name) {
    const int id = mj_name2id(m, mjOBJ_SITE, name);
    return Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * id);
  }
  void set_arm(const fr3::JointArray& q) {
    for (int j = 0; j < 7; ++j) d->qpos[sim->arm_qpos(j)] = q[j];
    mj_forward(m, d);
  }
};

TEST_F(Fr3, TcpAtReadyIsWithinOneMillimetreOfTheFactsSheet) {
  set_arm(fr3::kReady);
  EXPECT_LT((site("tcp") - Eigen::Vector3d(0.30689, 0, 0.48688)).norm(), 1e-3);
}

TEST_F(Fr3, FlangeAtZeroIsWithinOneMillimetreOfTheFactsSheet) {
  set_arm({0, 0, 0, 0, 0, 0, 0});
  EXPECT_LT((site("flange") - Eigen::Vector3d(0.088, 0, 0.926)).norm(), 1e-3);
}

TEST_F(Fr3, TcpAtReadyPointsDown) {
  set_arm(fr3::kReady);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->site_xmat + 9 * sim->tcp_site());
  EXPECT_LT((R - Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix()).norm(), 1e-6);
}

TEST_F(Fr3, JointRangesEqualTheOfficialSetA) {
  for (int j = 0; j < 7; ++j) {
    const int id = mj_name2id(m, mjOBJ_JOINT, ("joint" + std::to_string(j + 1)).c_str());
    EXPECT_TRUE(m->jnt_limited[id]);
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * id], fr3::kQMin[j]) << "joint" << j + 1;
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * id + 1], fr3::kQMax[j]) << "joint" << j + 1;
  }
}

TEST_F(Fr3, ServoTorqueLimitsAndControlRangesMatchTheJoints) {
  for (int j = 0; j < 7; ++j) {
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, ("act" + std::to_string(j + 1)).c_str());
    ASSERT_GE(a, 0);
    EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * a + 1], fr3::kTauMax[j]);
    EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * a], -fr3::kTauMax[j]);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a], fr3::kQMin[j]);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a + 1], fr3::kQMax[j]);
    EXPECT_EQ(m->actuator_biastype[a], mjBIAS_AFFINE);
  }
}

TEST_F(Fr3, ArmMassMatchesTheFactsSheet) {
  double arm = 0;
  for (int j = 1; j <= 7; ++j) arm += m->body_mass[mj_name2id(m, mjOBJ_BODY, ("link" + std::to_string(j)).c_str())];
  EXPECT_NEAR(arm, 15.4948, 1e-3);
}

TEST_F(Fr3, EveryKeyframeExistsIsFreeOfContactsAndWithinTheJointLimits) {
  for (const char* key : {"home", "ready", "kitchen_ready"}) {
    const int k = sim->keyframe(key);
    ASSERT_GE(k, 0) << key;
    mj_resetDataKeyframe(m, d, k);
    mj_forward(m, d);
    EXPECT_EQ(d->ncon, 0) << key;
    for (int j = 0; j < 7; ++j) {
      const int jid = mj_name2id(m, mjOBJ_JOINT, ("joint" + std::to_string(j + 1)).c_str());
      ASSERT_GE(jid, 0);
      const double q = d->qpos[m->jnt_qposadr[jid]];
      EXPECT_GT(q, m->jnt_range[2 * jid]) << key << " joint " << j + 1;
      EXPECT_LT(q, m->jnt_range[2 * jid + 1]) << key << " joint " << j + 1;
    }
  }
}

TEST_F(Fr3, Link0Link1ContactIsExcludedExplicitly) {
  const int b0 = mj_name2id(m, mjOBJ_BODY, "link0"), b1 = mj_name2id(m, mjOBJ_BODY, "link1");
  // MuJoCo 2.2.2 stores each exclude as ((body1 + 1) << 16) + body2 + 1.
  bool found = false;
  for (int i = 0; i < m->nexclude; ++i) {
    const int sig = m->exclude_signature[i];
    found |= sig == (((b0 + 1) << 16) + b1 + 1) || sig == (((b1 + 1) << 16) + b0 + 1);
  }
  EXPECT_TRUE(found);
}

TEST_F(Fr3, ArmHoldsHomeUnderGravityWithTheServos) {
  robot::BackendConfig config;
  config.initial_pose = "home";
  robot::MujocoBackend backend(*sim, config);
  const Eigen::Vector3d start = Eigen::Map<const Eigen::Vector3d>(backend.data()->site_xpos + 3 * sim->tcp_site());
  double drift = 0;
  backend.send_velocity({0, 0, 0, 0, 0, 0, 0});
  while (backend.read_state().time_s < 5.0) {
    backend.wait_for_tick();
    const Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(backend.data()->site_xpos + 3 * sim->tcp_site());
    drift = std::max(drift, (p - start).norm());
  }
  EXPECT_LT(drift, 1e-3);
}

TEST(Fr3ModelFile, MissingModelFileGivesAnErrorNamingIt) {
  try {
    SimModel::load_file("/nonexistent/fr3.xml");
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/fr3.xml"), std::string::npos);
  }
}

}  // namespace
}  // namespace semsafe::sim
