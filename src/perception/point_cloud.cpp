#include "perception/point_cloud.h"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <unordered_set>

namespace semsafe::perception {

Cloud backproject(const cv::Mat& depth_m, const cv::Mat& mask, const cv::Rect& roi, const CameraIntrinsics& k,
                  const Eigen::Isometry3d& T_world_cam, const BackprojectOptions& options) {
  Cloud out;
  const int stride = std::max(1, options.stride);
  const cv::Rect r = roi & cv::Rect(0, 0, depth_m.cols, depth_m.rows);
  if (r.empty()) return out;
  const Eigen::Matrix3f R = T_world_cam.linear().cast<float>();
  const Eigen::Vector3f t = T_world_cam.translation().cast<float>();
  const float inv_fx = static_cast<float>(1.0 / k.fx), inv_fy = static_cast<float>(1.0 / k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  // Align the sampling lattice to absolute pixel coordinates so every segment sees the same grid.
  const int v0 = (r.y + stride - 1) / stride * stride, u0 = (r.x + stride - 1) / stride * stride;
  out.reserve(static_cast<size_t>(r.area() / (stride * stride) + 1));
  for (int v = v0; v < r.y + r.height; v += stride) {
    const float* drow = depth_m.ptr<float>(v);
    const std::uint8_t* mrow = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(v);
    const float ry = (static_cast<float>(v) - cy) * inv_fy;
    for (int u = u0; u < r.x + r.width; u += stride) {
      if (mrow && !mrow[u]) continue;
      const float z = drow[u];
      if (!(z >= options.min_depth_m && z <= options.max_depth_m)) continue;   // also rejects NaN
      const Eigen::Vector3f p_cam((static_cast<float>(u) - cx) * inv_fx * z, ry * z, z);
      out.push_back(R * p_cam + t);
    }
  }
  return out;
}

AxisBox bounds(const Cloud& cloud) {
  AxisBox b;
  for (const auto& p : cloud) b.extend(p);
  return b;
}

VoxelGrid::VoxelGrid(float voxel_m) : voxel_(voxel_m) {
  if (!(voxel_m > 0)) throw std::invalid_argument("VoxelGrid: voxel size must be positive");
}

std::uint64_t VoxelGrid::pack(std::int64_t i, std::int64_t j, std::int64_t k) {
  constexpr std::int64_t kOffset = 1 << 20, kMask = (1 << 21) - 1;
  return (static_cast<std::uint64_t>((i + kOffset) & kMask) << 42) |
         (static_cast<std::uint64_t>((j + kOffset) & kMask) << 21) |
         static_cast<std::uint64_t>((k + kOffset) & kMask);
}

std::uint64_t VoxelGrid::key_of(const Eigen::Vector3f& p) const {
  return pack(static_cast<std::int64_t>(std::floor(p.x() / voxel_)), static_cast<std::int64_t>(std::floor(p.y() / voxel_)),
              static_cast<std::int64_t>(std::floor(p.z() / voxel_)));
}

void VoxelGrid::add(const Eigen::Vector3f& p, std::uint32_t weight) {
  Cell& c = cells_[key_of(p)];
  c.sum += weight * p.cast<double>();
  c.count += weight;
  box_.extend(p);
}

void VoxelGrid::add(const Cloud& cloud) {
  for (const auto& p : cloud) add(p);
}

void VoxelGrid::merge(const VoxelGrid& other) {
  for (const auto& [key, cell] : other.cells_) {
    Cell& c = cells_[key];
    c.sum += cell.sum;
    c.count += cell.count;
  }
  if (!other.cells_.empty()) {
    box_.extend(other.box_.min);
    box_.extend(other.box_.max);
  }
}

Cloud VoxelGrid::centroids() const {
  Cloud out;
  out.reserve(cells_.size());
  for (const auto& [key, cell] : cells_) out.push_back((cell.sum / cell.count).cast<float>());
  return out;
}

bool VoxelGrid::has_centroid_near(const Eigen::Vector3f& p, float radius_m) const {
  const int reach = static_cast<int>(std::ceil(radius_m / voxel_));
  const float r2 = radius_m * radius_m;
  const auto i0 = static_cast<std::int64_t>(std::floor(p.x() / voxel_));
  const auto j0 = static_cast<std::int64_t>(std::floor(p.y() / voxel_));
  const auto k0 = static_cast<std::int64_t>(std::floor(p.z() / voxel_));
  for (int di = -reach; di <= reach; ++di)
    for (int dj = -reach; dj <= reach; ++dj)
      for (int dk = -reach; dk <= reach; ++dk) {
        const auto it = cells_.find(pack(i0 + di, j0 + dj, k0 + dk));
        if (it == cells_.end()) continue;
        const Eigen::Vector3f c = (it->second.sum / it->second.count).cast<float>();
        if ((c - p).squaredNorm() <= r2) return true;
      }
  return false;
}

double VoxelGrid::near_fraction(const Cloud& points, float radius_m) const {
  if (points.empty() || cells_.empty()) return 0.0;
  size_t near = 0;
  for (const auto& p : points) near += has_centroid_near(p, radius_m) ? 1 : 0;
  return static_cast<double>(near) / static_cast<double>(points.size());
}

void VoxelGrid::retain_cells_of(const Cloud& keep) {
  std::unordered_set<std::uint64_t> keys;
  for (const auto& p : keep) keys.insert(key_of(p));
  AxisBox box;
  for (auto it = cells_.begin(); it != cells_.end();) {
    if (keys.count(it->first)) {
      box.extend((it->second.sum / it->second.count).cast<float>());
      ++it;
    } else {
      it = cells_.erase(it);
    }
  }
  box_ = box;
}

Cloud voxel_downsample(const Cloud& cloud, float voxel_m) {
  VoxelGrid grid(voxel_m);
  grid.add(cloud);
  return grid.centroids();
}

Cloud remove_statistical_outliers(const Cloud& cloud, int k, double std_mul) {
  if (static_cast<int>(cloud.size()) <= k) return cloud;
  pcl::PointCloud<pcl::PointXYZ>::Ptr in(new pcl::PointCloud<pcl::PointXYZ>);
  in->resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) (*in)[i] = pcl::PointXYZ(cloud[i].x(), cloud[i].y(), cloud[i].z());
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(in);
  sor.setMeanK(k);
  sor.setStddevMulThresh(std_mul);
  pcl::Indices kept;
  sor.filter(kept);
  Cloud out;
  out.reserve(kept.size());
  for (const auto i : kept) out.push_back(cloud[static_cast<size_t>(i)]);
  return out;
}

Eigen::Vector3d centroid(const Cloud& cloud) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : cloud) sum += p.cast<double>();
  return cloud.empty() ? sum : Eigen::Vector3d(sum / static_cast<double>(cloud.size()));
}

}  // namespace semsafe::perception
