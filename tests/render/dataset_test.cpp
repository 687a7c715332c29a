// The dataset writer: the documented layout, readable images of the right types, and no partial
// output when rendering fails.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/io.h"
#include "render/dataset.h"
#include "support/test_data.h"

namespace semsafe::render {
namespace {
namespace fs = std::filesystem;

RenderSettings small(int frames) {
  RenderSettings s;
  s.width = 160;
  s.height = 120;
  s.frames = frames;
  return s;
}

TEST(Dataset, WritesTheDocumentedLayout) {
  test::TempDir tmp;
  const std::string out = tmp.file("books");
  render_dataset(sim::load_scene("books"), small(3), out);
  for (const char* f : {"dataset.json", "intrinsics.json", "objects.json", "poses.txt", "associations.txt"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  for (const char* sub : {"color", "depth", "seg"})
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(fs::exists(out + "/" + sub + "/00000" + std::to_string(i) + ".png"));
  const auto intr = nlohmann::json::parse(core::read_text_file(out + "/intrinsics.json"));
  EXPECT_EQ(intr["width"], 160);
  EXPECT_EQ(intr["depth_scale"], 1000.0);
  const auto meta = nlohmann::json::parse(core::read_text_file(out + "/dataset.json"));
  EXPECT_EQ(meta["format"], "semsafe-rgbd-1");
  EXPECT_NE(meta["model"].get<std::string>().find("scene=books"), std::string::npos);
}

TEST(Dataset, ImagesHaveTheDocumentedTypes) {
  test::TempDir tmp;
  render_dataset(sim::load_scene("books"), small(1), tmp.path() + "/d");
  const cv::Mat color = cv::imread(tmp.path() + "/d/color/000000.png", cv::IMREAD_UNCHANGED);
  const cv::Mat depth = cv::imread(tmp.path() + "/d/depth/000000.png", cv::IMREAD_UNCHANGED);
  const cv::Mat seg = cv::imread(tmp.path() + "/d/seg/000000.png", cv::IMREAD_UNCHANGED);
  EXPECT_EQ(color.type(), CV_8UC3);
  EXPECT_EQ(depth.type(), CV_16UC1);
  EXPECT_EQ(seg.type(), CV_16UC1);
  double lo, hi;
  cv::minMaxLoc(depth, &lo, &hi, nullptr, nullptr, depth > 0);
  EXPECT_GT(lo, 300);    // mm: the camera is about 1.3 m from the table centre
  EXPECT_LT(hi, 8000);
}

TEST(Dataset, PosesFileHasOneRigidPosePerFrame) {
  test::TempDir tmp;
  render_dataset(sim::load_scene("books"), small(4), tmp.path() + "/d");
  std::ifstream in(tmp.path() + "/d/poses.txt");
  int index, n = 0;
  double tx, ty, tz, qx, qy, qz, qw;
  while (in >> index >> tx >> ty >> tz >> qx >> qy >> qz >> qw) {
    EXPECT_EQ(index, n++);
    EXPECT_NEAR(qx * qx + qy * qy + qz * qz + qw * qw, 1.0, 1e-6);
  }
  EXPECT_EQ(n, 4);
}

TEST(Dataset, ExistingOutputIsReplacedWhole) {
  test::TempDir tmp;
  const std::string out = tmp.path() + "/d";
  render_dataset(sim::load_scene("books"), small(3), out);
  render_dataset(sim::load_scene("books"), small(1), out);
  EXPECT_FALSE(fs::exists(out + "/color/000002.png"));
}

TEST(Dataset, AFolderHoldingTheUsersFilesIsRefusedAndKeepsThem) {
  test::TempDir tmp;
  const std::string out = tmp.path() + "/d";
  fs::create_directories(out);
  { std::ofstream(out + "/thesis.tex") << "mine"; }
  EXPECT_THROW(render_dataset(sim::load_scene("books"), small(1), out), RenderError);
  EXPECT_EQ(core::read_text_file(out + "/thesis.tex"), "mine");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);
  { std::ofstream(tmp.path() + "/file") << "mine"; }
  EXPECT_THROW(render_dataset(sim::load_scene("books"), small(1), tmp.path() + "/file"), RenderError);
  EXPECT_EQ(core::read_text_file(tmp.path() + "/file"), "mine");
}

TEST(Dataset, NothingIsWrittenBesideTheFolder) {
  test::TempDir tmp;
  render_dataset(sim::load_scene("books"), small(1), tmp.path() + "/d");
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp.path()), fs::directory_iterator()), 1);
}

TEST(Dataset, AFailedRenderLeavesNoOutputBehind) {
  test::TempDir tmp;
  auto s = small(2);
  s.robot_pose = "no_such_keyframe";
  EXPECT_THROW(render_dataset(sim::load_scene("books"), s, tmp.path() + "/d"), RenderError);
  EXPECT_TRUE(fs::is_empty(tmp.path()));
}

TEST(Dataset, PoseNoisePerturbsOnlyTheWrittenPoses) {
  test::TempDir tmp;
  auto s = small(2);
  render_dataset(sim::load_scene("books"), s, tmp.path() + "/clean");
  s.pose_noise_m = 0.003;
  s.pose_noise_deg = 0.3;
  s.seed = 4;
  render_dataset(sim::load_scene("books"), s, tmp.path() + "/noisy");
  EXPECT_NE(core::read_text_file(tmp.path() + "/clean/poses.txt"), core::read_text_file(tmp.path() + "/noisy/poses.txt"));
  const cv::Mat a = cv::imread(tmp.path() + "/clean/depth/000000.png", cv::IMREAD_UNCHANGED);
  const cv::Mat b = cv::imread(tmp.path() + "/noisy/depth/000000.png", cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace semsafe::render
