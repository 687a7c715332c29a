// Specification of back-projection and of the voxel grid used for downsampling and association.
#include <gtest/gtest.h>

#include "perception/point_cloud.h"
#include "synthetic.h"

namespace semsafe::perception {
namespace {

// A camera 0.8 m above a large plane z = 0, looking down at 45 degrees.
struct PlaneView {
  CameraIntrinsics k = testing::make_intrinsics(320, 240);
  testing::SyntheticBox plane{7, {2.0, 2.0, 0.01}, testing::make_pose({0, 0, -0.01})};
  Eigen::Isometry3d T = testing::look_at({-0.8, 0.0, 0.8}, {0.0, 0.0, 0.0});
  RgbdFrame frame = testing::render_boxes({plane}, k, T);
};

TEST(Backprojection, SyntheticPlaneLandsOnThePlane) {
  const PlaneView v;
  const Cloud pts = backproject(v.frame.depth_m, cv::Mat(), cv::Rect(0, 0, 320, 240), v.k, v.T, {});
  ASSERT_GT(pts.size(), 70000u);   // nearly every pixel sees the plane
  for (const auto& p : pts) ASSERT_NEAR(p.z(), 0.0f, 2e-4f);
  // The image centre ray hits the look-at point.
  const float zc = v.frame.depth_m.at<float>(120, 160);
  cv::Mat one = cv::Mat::zeros(240, 320, CV_8UC1);
  one.at<std::uint8_t>(120, 160) = 255;
  const Cloud centre = backproject(v.frame.depth_m, one, cv::Rect(0, 0, 320, 240), v.k, v.T, {});
  ASSERT_EQ(centre.size(), 1u);
  EXPECT_NEAR(zc, std::sqrt(2.0 * 0.8 * 0.8), 0.01);
  EXPECT_LT(centre[0].norm(), 0.01f);
}

TEST(Backprojection, UsesOnlyMaskedPixelsWithValidDepthOnTheStrideLattice) {
  PlaneView v;
  cv::Mat mask = cv::Mat::zeros(240, 320, CV_8UC1);
  mask(cv::Rect(100, 100, 20, 10)).setTo(255);
  v.frame.depth_m.at<float>(100, 100) = 0.0f;                                        // dropout
  v.frame.depth_m.at<float>(102, 102) = std::numeric_limits<float>::quiet_NaN();     // garbage
  BackprojectOptions o;
  o.stride = 2;
  const Cloud pts = backproject(v.frame.depth_m, mask, cv::Rect(100, 100, 20, 10), v.k, v.T, o);
  EXPECT_EQ(pts.size(), 10u * 5u - 2u);
}

TEST(Backprojection, MapsCameraPointsThroughThePose) {
  CameraIntrinsics k = testing::make_intrinsics(4, 4);
  cv::Mat depth(4, 4, CV_32FC1, cv::Scalar(2.0f));
  const Eigen::Isometry3d T = testing::make_pose({1.0, 2.0, 3.0}, Eigen::Vector3d::UnitX(), M_PI / 2);
  cv::Mat mask = cv::Mat::zeros(4, 4, CV_8UC1);
  mask.at<std::uint8_t>(0, 3) = 255;   // u = 3, v = 0
  const Cloud pts = backproject(depth, mask, cv::Rect(0, 0, 4, 4), k, T, {});
  ASSERT_EQ(pts.size(), 1u);
  const Eigen::Vector3d p_cam((3 - k.cx) / k.fx * 2.0, (0 - k.cy) / k.fy * 2.0, 2.0);
  EXPECT_LT((pts[0].cast<double>() - T * p_cam).norm(), 1e-5);
}

TEST(VoxelGrid, DownsamplesToOneCentroidPerOccupiedVoxel) {
  Cloud pts = {{0.001f, 0.001f, 0.001f}, {0.003f, 0.005f, 0.007f}, {0.015f, 0.0f, 0.0f}};
  const Cloud out = voxel_downsample(pts, 0.01f);
  ASSERT_EQ(out.size(), 2u);
  bool found_mean = false;
  for (const auto& p : out) found_mean = found_mean || (p - Eigen::Vector3f(0.002f, 0.003f, 0.004f)).norm() < 1e-6f;
  EXPECT_TRUE(found_mean);
}

TEST(VoxelGrid, NearFractionIsOneForItselfAndZeroForADistantCopy) {
  Cloud pts;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) pts.emplace_back(0.005f * i, 0.005f * j, 0.0f);
  VoxelGrid grid(0.01f);
  grid.add(pts);
  EXPECT_DOUBLE_EQ(grid.near_fraction(pts, 0.01f), 1.0);
  Cloud shifted = pts;
  for (auto& p : shifted) p.z() += 0.05f;
  EXPECT_DOUBLE_EQ(grid.near_fraction(shifted, 0.015f), 0.0);
  Cloud half = pts;
  for (size_t i = 0; i < half.size() / 2; ++i) half[i].z() += 0.05f;
  EXPECT_NEAR(grid.near_fraction(half, 0.015f), 0.5, 1e-9);
}

TEST(VoxelGrid, MergeEqualsAddingTheUnion) {
  Cloud a = {{0.001f, 0, 0}, {0.2f, 0, 0}}, b = {{0.003f, 0, 0}, {0.5f, 0, 0}};
  VoxelGrid ga(0.01f), gb(0.01f), gu(0.01f);
  ga.add(a);
  gb.add(b);
  ga.merge(gb);
  gu.add(a);
  gu.add(b);
  EXPECT_EQ(ga.size(), gu.size());
  EXPECT_DOUBLE_EQ(ga.near_fraction(gu.centroids(), 1e-6f), 1.0);
  EXPECT_FLOAT_EQ(ga.box().max.x(), 0.5f);
}

TEST(OutlierRemoval, DropsAnIsolatedPointAndKeepsTheSurface) {
  Cloud pts;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) pts.emplace_back(0.01f * i, 0.01f * j, 0.0f);
  pts.emplace_back(0.15f, 0.15f, 0.5f);
  const Cloud kept = remove_statistical_outliers(pts, 8, 2.5, 0.03f);
  EXPECT_EQ(kept.size(), 900u);
  for (const auto& p : kept) EXPECT_EQ(p.z(), 0.0f);
}

}  // namespace
}  // namespace semsafe::perception

namespace semsafe::perception {
namespace {

TEST(OutlierRemoval, GridSearchAgreesWithPclOnANoisyVoxelisedSurface) {
  std::mt19937_64 rng(3);
  testing::Points surface = testing::sample_box({0.2, 0.15, 0.05}, testing::make_pose({0.4, 0.0, 0.05}), 0.004, false);
  testing::add_noise(surface, 0.002, rng);
  Cloud cloud;
  for (const auto& p : surface) cloud.push_back(p.cast<float>());
  cloud = voxel_downsample(cloud, 0.01f);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  for (int i = 0; i < 30; ++i) cloud.emplace_back(0.4f + u(rng), u(rng), 0.3f + u(rng));   // flying points
  const Cloud ours = remove_statistical_outliers(cloud, 8, 2.5, 0.03f);
  const Cloud pcl = remove_statistical_outliers_pcl(cloud, 8, 2.5);
  VoxelGrid ours_grid(0.001f), pcl_grid(0.001f);
  ours_grid.add(ours);
  pcl_grid.add(pcl);
  // Same points kept, up to 1% of the cloud; and no flying point survives either filter.
  const double ours_in_pcl = ours_grid.size() ? pcl_grid.near_fraction(ours, 1e-6f) : 0.0;
  EXPECT_GT(ours_in_pcl, 0.99);
  EXPECT_NEAR(static_cast<double>(ours.size()), static_cast<double>(pcl.size()), 0.01 * cloud.size());
  for (const auto& p : ours) EXPECT_LT(p.z(), 0.13f);
}

}  // namespace
}  // namespace semsafe::perception
