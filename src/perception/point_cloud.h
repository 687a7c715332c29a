// World-frame point clouds from depth pixels, and the voxel grid that both downsamples them and
// serves as the spatial index for association (a radius query touches at most 27 cells).
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "perception/rgbd_frame.h"
#include "perception/segmenter.h"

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

// The segment's pixels (mask, or id_image == id, inside bbox) lifted like backproject(); appended
// to out so that the caller's buffer is reused across segments and frames.
void backproject_segment(const cv::Mat& depth_m, const Segment& segment, const CameraIntrinsics& k,
                         const Eigen::Isometry3d& T_world_cam, const BackprojectOptions& options, Cloud& out);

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
  // Empties the grid (keeping its memory) and sets a new voxel size.
  void reset(float voxel_m);
  void add(const Eigen::Vector3f& p, std::uint32_t weight = 1);
  void add(const Cloud& cloud);
  void merge(const VoxelGrid& other);   // same voxel size
  Cloud centroids() const;
  size_t size() const { return cells_.size(); }
  bool empty() const { return cells_.empty(); }
  float voxel_size() const { return voxel_; }
  const AxisBox& box() const { return box_; }
  // Fraction of the points that have a voxel centroid of this grid within radius_m.
  double near_fraction(const Cloud& points, float radius_m) const;
  bool has_centroid_near(const Eigen::Vector3f& p, float radius_m) const;
  // Centroids within radius_m of p (appended to out).
  void centroids_near(const Eigen::Vector3f& p, float radius_m, Cloud& out) const;
  void reserve(size_t cells);
  // Bucketing without accumulation: the index of p's cell (created if new), and the indices of the
  // existing cells among the 27 around p's.
  std::int32_t insert_key_of(const Eigen::Vector3f& p);
  void neighbour_cells(const Eigen::Vector3f& p, std::vector<std::int32_t>& out) const;

 private:
  struct Cell {
    std::uint64_t key = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::uint32_t count = 0;
    Eigen::Vector3f centroid() const { return (sum / count).cast<float>(); }
  };
  friend void voxel_downsample(const Cloud&, float, VoxelGrid&, Cloud&);
  friend void non_isolated_centroids(const VoxelGrid&, int, Cloud&);
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::uint64_t key_of(const Eigen::Vector3f& p) const;
  static std::uint64_t pack(std::int64_t i, std::int64_t j, std::int64_t k);
  // Open addressing with linear probing: the hot loop of association is a few hash look-ups per
  // point, where std::unordered_map's node chasing cost 3-5x.
  std::int32_t find(std::uint64_t key) const;
  Cell& find_or_insert(std::uint64_t key);
  void rehash(size_t capacity);
  float voxel_;
  std::vector<Cell> cells_;
  std::vector<std::uint64_t> slot_keys_;
  std::vector<std::int32_t> slot_cells_;
  AxisBox box_;
};

Cloud voxel_downsample(const Cloud& cloud, float voxel_m);
// The same into out, with a caller-owned grid (reset here) so that no memory is allocated per call.
void voxel_downsample(const Cloud& cloud, float voxel_m, VoxelGrid& grid, Cloud& out);

// The centroids of the grid's cells that have at least min_neighbours occupied cells among their 26
// neighbours: the per-segment filter against isolated flying pixels (a few look-ups per voxel).
void non_isolated_centroids(const VoxelGrid& grid, int min_neighbours, Cloud& out);

// Buffers of the outlier removal, reused across calls (fresh pages are costly in the hot loop).
struct OutlierWorkspace {
  VoxelGrid cells{1.0f};
  std::vector<std::int32_t> cell_of, neighbours;
  std::vector<std::uint32_t> start, fill, order;
  std::vector<double> mean_dist;
  std::vector<float> cand_x, cand_y, cand_z, cand_d2, cand_near;   // one cell's neighbourhood, structure of arrays
};

// Statistical outlier removal, PCL's statistic: drops points whose mean distance to their k nearest
// neighbours exceeds the cloud's mean by std_mul standard deviations (but never below twice the
// mean, which keeps surface edges and corners). Neighbours are searched within search_radius_m in a
// grid (missing ones count as at the radius, a lower bound), which is exact for voxel-downsampled
// clouds and about 5x faster than PCL's FLANN search here. Clouds of <= k points are returned as is.
Cloud remove_statistical_outliers(const Cloud& cloud, int k, double std_mul, float search_radius_m);
Cloud remove_statistical_outliers(const Cloud& cloud, int k, double std_mul, float search_radius_m, OutlierWorkspace& ws);
// The same filter through pcl::StatisticalOutlierRemoval (exact kNN), for reference and tests.
Cloud remove_statistical_outliers_pcl(const Cloud& cloud, int k, double std_mul);

Eigen::Vector3d centroid(const Cloud& cloud);

}  // namespace semsafe::perception
