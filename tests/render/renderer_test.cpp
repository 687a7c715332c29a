// The headless renderer: depth is metric and consistent with the intrinsics and camera pose,
// segmentation ids name the scene's objects, and the noise model is seeded.
#include <gtest/gtest.h>

#include <map>

#include "render/camera_trajectory.h"
#include "render/depth_noise.h"
#include "render/renderer.h"

namespace semsafe::render {
namespace {

struct RenderedScene : ::testing::Test {
  static void SetUpTestSuite() {
    scene = new sim::SceneDescription(sim::load_scene("laptop_books"));
    model = sim::SimModel::build(*scene, sim::load_held_object("none")).release();
    data = mj_makeData(model->model());
    mj_resetDataKeyframe(model->model(), data, model->keyframe("ready"));
    mj_forward(model->model(), data);
    renderer = new Renderer(*model, 320, 240);
    for (const auto& view : orbit_trajectory(scene->scan, 3)) {
      frames.emplace_back();
      renderer->render(data, view, frames.back());
    }
  }
  static void TearDownTestSuite() {
    delete renderer;
    mj_deleteData(data);
    delete model;
    delete scene;
    frames.clear();
  }
  // World point of pixel (u, v); false where there is no depth.
  static bool world_point(const RgbdFrame& f, int u, int v, Eigen::Vector3d& x) {
    const float z = f.depth_m.at<float>(v, u);
    if (z <= 0) return false;
    x = f.T_world_cam * back_project(renderer->intrinsics(), u, v, z);
    return true;
  }
  static sim::SceneDescription* scene;
  static sim::SimModel* model;
  static mjData* data;
  static Renderer* renderer;
  static std::vector<RgbdFrame> frames;
};
sim::SceneDescription* RenderedScene::scene = nullptr;
sim::SimModel* RenderedScene::model = nullptr;
mjData* RenderedScene::data = nullptr;
Renderer* RenderedScene::renderer = nullptr;
std::vector<RgbdFrame> RenderedScene::frames;

TEST_F(RenderedScene, BackProjectedDepthOfTheBooksLandsOnTheirSurfaceWithinTwoMillimetres) {
  const auto* books = scene->find("books");
  int pixels = 0;
  for (const auto& f : frames)
    for (int v = 0; v < f.seg.rows; ++v)
      for (int u = 0; u < f.seg.cols; ++u) {
        Eigen::Vector3d x;
        if (f.seg.at<std::uint16_t>(v, u) != books->instance_id || !world_point(f, u, v, x)) continue;
        ++pixels;
        ASSERT_LT(std::abs(books->distance(x)), 2e-3) << "pixel " << u << "," << v;
      }
  EXPECT_GT(pixels, 200);
}

TEST_F(RenderedScene, TheTableTopIsFlatAtZeroHeight) {
  const auto* table = scene->find("table");
  int pixels = 0;
  for (const auto& f : frames)
    for (int v = 0; v < f.seg.rows; v += 2)
      for (int u = 0; u < f.seg.cols; u += 2) {
        Eigen::Vector3d x;
        if (f.seg.at<std::uint16_t>(v, u) != table->instance_id || !world_point(f, u, v, x)) continue;
        // Only the top face: inside the footprint away from the edges, above the legs.
        const Eigen::Vector3d local = table->pose.inverse() * x;
        if (std::abs(local.x()) > 0.58 || std::abs(local.y()) > 0.73 || local.z() < -0.03) continue;
        ++pixels;
        ASSERT_NEAR(x.z(), 0.0, 2e-3);
      }
  EXPECT_GT(pixels, 1000);
}

TEST_F(RenderedScene, SegmentationIdsAreSceneObjectsRobotOrBackground) {
  for (const auto& f : frames)
    for (int v = 0; v < f.seg.rows; ++v)
      for (int u = 0; u < f.seg.cols; ++u) {
        const int id = f.seg.at<std::uint16_t>(v, u);
        ASSERT_TRUE(id == 0 || id == sim::kRobotInstance || scene->find_instance(id)) << id;
      }
}

TEST_F(RenderedScene, EverySegmentedPixelBackProjectsOntoItsOwnObject) {
  std::map<int, int> hits;
  for (const auto& f : frames)
    for (int v = 0; v < f.seg.rows; v += 3)
      for (int u = 0; u < f.seg.cols; u += 3) {
        const int id = f.seg.at<std::uint16_t>(v, u);
        Eigen::Vector3d x;
        if (id == 0 || id == sim::kRobotInstance || !world_point(f, u, v, x)) continue;
        const auto* obj = scene->find_instance(id);
        EXPECT_LT(std::abs(obj->distance(x)), 2e-3) << obj->name;
        ++hits[id];
      }
  for (const auto& o : scene->objects) EXPECT_GT(hits[o.instance_id], 10) << o.name << " not visible";
}

TEST_F(RenderedScene, TheRobotIsVisibleInEveryFrame) {
  for (const auto& f : frames) EXPECT_GT(cv::countNonZero(f.seg == sim::kRobotInstance), 100);
}

TEST_F(RenderedScene, EveryObjectPixelHasDepthAndOnlyEmptySkyHasNone) {
  for (const auto& f : frames) {
    EXPECT_EQ(cv::countNonZero((f.seg != 0) & (f.depth_m == 0)), 0);
    EXPECT_GT(cv::countNonZero(f.depth_m == 0), 0);   // the sky above the horizon
    EXPECT_GT(cv::norm(f.color, cv::NORM_L1), 0.0);
  }
}

TEST_F(RenderedScene, CameraPosesAreRigidAndLookAtTheTable) {
  for (const auto& f : frames) {
    const Eigen::Matrix3d R = f.T_world_cam.linear();
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-6);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-6);
    const Eigen::Vector3d to_target = (scene->scan.lookat - f.T_world_cam.translation()).normalized();
    EXPECT_GT(to_target.dot(R.col(2)), 0.999);
  }
}

TEST_F(RenderedScene, ShadowsChangeTheColourOnlyNotDepthOrSegmentation) {
  Renderer plain(*model, 320, 240);
  plain.set_shadows(false);
  RgbdFrame f;
  plain.render(data, orbit_trajectory(scene->scan, 3)[0], f);
  const RgbdFrame& shadowed = frames[0];
  EXPECT_EQ(cv::norm(f.depth_m, shadowed.depth_m, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(f.seg, shadowed.seg, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(f.color, shadowed.color, cv::NORM_L1), 0.0);   // the switch does something
}

TEST(DepthNoise, IsDeterministicForASeedAndDifferentAcrossSeeds) {
  cv::Mat base(60, 80, CV_32FC1, cv::Scalar(1.0f));
  base(cv::Rect(20, 20, 20, 20)) = 0.6f;
  cv::Mat a = base.clone(), b = base.clone(), c = base.clone();
  DepthNoiseSettings s;
  apply_depth_noise(a, s, 5);
  apply_depth_noise(b, s, 5);
  apply_depth_noise(c, s, 6);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
}

TEST(DepthNoise, NoiseGrowsWithDistanceAndEdgesDropOut) {
  cv::Mat near(100, 100, CV_32FC1, cv::Scalar(0.5f)), far(100, 100, CV_32FC1, cv::Scalar(2.5f));
  DepthNoiseSettings s;
  s.random_dropout_prob = 0;
  cv::Mat n = near.clone(), f = far.clone();
  apply_depth_noise(n, s, 1);
  apply_depth_noise(f, s, 1);
  cv::Scalar mn, sn, mf, sf;
  cv::meanStdDev(n - near, mn, sn, n > 0);
  cv::meanStdDev(f - far, mf, sf, f > 0);
  EXPECT_GT(sf[0], 3 * sn[0]);
  cv::Mat step(50, 50, CV_32FC1, cv::Scalar(1.0f));
  step.colRange(25, 50) = 1.5f;
  apply_depth_noise(step, s, 2);
  const int edge_drops = cv::countNonZero(step.colRange(24, 26) == 0);
  const int inner_drops = cv::countNonZero(step.colRange(5, 15) == 0);
  EXPECT_GT(edge_drops, 20);
  EXPECT_EQ(inner_drops, 0);
}

}  // namespace
}  // namespace semsafe::render
