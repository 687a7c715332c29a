// World-frame point clouds from depth pixels, and the voxel grid that both downsamples them and
// serves as the spatial index for association (a radius query touches at most 27 cells).
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "perception/rgbd_frame.h"

namespace semsafe::perception {

using Cloud = std::vector<Eigen::Vector3f>;   // world frame, m

struct BackprojectOptions {
  int stride = 1;              // use pixels with u % stride == 0 and v % stride == 0
  float min_depth_m = 0.05f;   // closer or farther readings are treated as invalid
  float max_depth_m = 8.0f;
};

// Pixels of `mask` (CV_8UC1, non-zero; searched inside roi) with valid depth, lifted with the
// pinhole model p_cam = ((u-cx) z/fx, (v-cy) z/fy, z) and mapped to the world with T_world_cam.
Cloud backproject(const cv::Mat& depth_m, const cv::Mat& mask, const cv::Rect& roi, const CameraIntrinsics& k,
                  const Eigen::Isometry3d& T_world_cam, const BackprojectOptions& options);

struct AxisBox {
  Eigen::Vector3f min = Eigen::Vector3f::Constant(1e30f), max = Eigen::Vector3f::Constant(-1e30f);
  void extend(const Eigen::Vector3f& p) { min = min.cwiseMin(p); max = max.cwiseMax(p); }
  bool intersects(const AxisBox& o, float pad) const {
    return (min.array() - pad <= o.max.array()).all() && (o.min.array() - pad <= max.array()).all();
  }
};
AxisBox bounds(const Cloud& cloud);

// Running per-voxel centroids: adding clouds and reading the centroids is the same as voxel-grid
// downsampling their union, without re-sorting.
class VoxelGrid {
 public:
  explicit VoxelGrid(float voxel_m);
  void add(const Eigen::Vector3f& p, std::uint32_t weight = 1);
  void add(const Cloud& cloud);
  void merge(const VoxelGrid& other);   // same voxel size
  Cloud centroids() const;
  size_t size() const { return cells_.size(); }
  float voxel_size() const { return voxel_; }
  const AxisBox& box() const { return box_; }
  // Fraction of the points that have a voxel centroid of this grid within radius_m.
  double near_fraction(const Cloud& points, float radius_m) const;
  bool has_centroid_near(const Eigen::Vector3f& p, float radius_m) const;
  // Keeps the cells whose centroid is in `keep` (by cell); used after outlier removal.
  void retain_cells_of(const Cloud& keep);

 private:
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::uint32_t count = 0;
  };
  std::uint64_t key_of(const Eigen::Vector3f& p) const;
  static std::uint64_t pack(std::int64_t i, std::int64_t j, std::int64_t k);
  float voxel_;
  std::unordered_map<std::uint64_t, Cell> cells_;
  AxisBox box_;
};

Cloud voxel_downsample(const Cloud& cloud, float voxel_m);

// PCL statistical outlier removal: drops points whose mean distance to their k nearest neighbours
// exceeds the cloud's mean by std_mul standard deviations. Clouds of <= k points are returned as is.
Cloud remove_statistical_outliers(const Cloud& cloud, int k, double std_mul);

Eigen::Vector3d centroid(const Cloud& cloud);

}  // namespace semsafe::perception
