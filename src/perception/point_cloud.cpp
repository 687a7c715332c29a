#include "perception/point_cloud.h"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

void backproject_segment(const cv::Mat& depth_m, const Segment& segment, const CameraIntrinsics& k,
                         const Eigen::Isometry3d& T_world_cam, const BackprojectOptions& options, Cloud& out) {
  const bool by_id = segment.mask.empty();
  if (by_id && segment.id_image.empty()) return;
  const int stride = std::max(1, options.stride);
  const cv::Rect r = segment.bbox & cv::Rect(0, 0, depth_m.cols, depth_m.rows);
  if (r.empty()) return;
  const Eigen::Matrix3f R = T_world_cam.linear().cast<float>();
  const Eigen::Vector3f t = T_world_cam.translation().cast<float>();
  const float inv_fx = static_cast<float>(1.0 / k.fx), inv_fy = static_cast<float>(1.0 / k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  const int v0 = (r.y + stride - 1) / stride * stride, u0 = (r.x + stride - 1) / stride * stride;
  const auto id = static_cast<std::uint16_t>(segment.id);
  for (int v = v0; v < r.y + r.height; v += stride) {
    const float* drow = depth_m.ptr<float>(v);
    const std::uint8_t* mrow = by_id ? nullptr : segment.mask.ptr<std::uint8_t>(v);
    const std::uint16_t* irow = by_id ? segment.id_image.ptr<std::uint16_t>(v) : nullptr;
    const float ry = (static_cast<float>(v) - cy) * inv_fy;
    for (int u = u0; u < r.x + r.width; u += stride) {
      if (by_id ? irow[u] != id : !mrow[u]) continue;
      const float z = drow[u];
      if (!(z >= options.min_depth_m && z <= options.max_depth_m)) continue;
      out.push_back(R * Eigen::Vector3f((static_cast<float>(u) - cx) * inv_fx * z, ry * z, z) + t);
    }
  }
}

AxisBox bounds(const Cloud& cloud) {
  AxisBox b;
  for (const auto& p : cloud) b.extend(p);
  return b;
}

namespace {

std::uint64_t mix(std::uint64_t x) {   // splitmix64 finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

VoxelGrid::VoxelGrid(float voxel_m) : voxel_(voxel_m) {
  if (!(voxel_m > 0)) throw std::invalid_argument("VoxelGrid: voxel size must be positive");
}

void VoxelGrid::reset(float voxel_m) {
  if (!(voxel_m > 0)) throw std::invalid_argument("VoxelGrid: voxel size must be positive");
  voxel_ = voxel_m;
  cells_.clear();
  std::fill(slot_keys_.begin(), slot_keys_.end(), kEmpty);
  box_ = AxisBox{};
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

std::int32_t VoxelGrid::find(std::uint64_t key) const {
  if (slot_keys_.empty()) return -1;
  const size_t mask = slot_keys_.size() - 1;
  for (size_t s = mix(key) & mask;; s = (s + 1) & mask) {
    if (slot_keys_[s] == key) return slot_cells_[s];
    if (slot_keys_[s] == kEmpty) return -1;
  }
}

void VoxelGrid::rehash(size_t capacity) {
  slot_keys_.assign(capacity, kEmpty);
  slot_cells_.assign(capacity, -1);
  const size_t mask = capacity - 1;
  for (size_t c = 0; c < cells_.size(); ++c) {
    size_t s = mix(cells_[c].key) & mask;
    while (slot_keys_[s] != kEmpty) s = (s + 1) & mask;
    slot_keys_[s] = cells_[c].key;
    slot_cells_[s] = static_cast<std::int32_t>(c);
  }
}

VoxelGrid::Cell& VoxelGrid::find_or_insert(std::uint64_t key) {
  if (2 * (cells_.size() + 1) > slot_keys_.size()) rehash(std::max<size_t>(64, 2 * slot_keys_.size()));
  const size_t mask = slot_keys_.size() - 1;
  size_t s = mix(key) & mask;
  for (; slot_keys_[s] != kEmpty; s = (s + 1) & mask)
    if (slot_keys_[s] == key) return cells_[static_cast<size_t>(slot_cells_[s])];
  slot_keys_[s] = key;
  slot_cells_[s] = static_cast<std::int32_t>(cells_.size());
  cells_.push_back(Cell{key, Eigen::Vector3d::Zero(), 0});
  return cells_.back();
}

void VoxelGrid::add(const Eigen::Vector3f& p, std::uint32_t weight) {
  Cell& c = find_or_insert(key_of(p));
  c.sum += weight * p.cast<double>();
  c.count += weight;
  box_.extend(p);
}

void VoxelGrid::add(const Cloud& cloud) {
  for (const auto& p : cloud) add(p);
}

void VoxelGrid::merge(const VoxelGrid& other) {
  for (const Cell& cell : other.cells_) {
    Cell& c = find_or_insert(cell.key);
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
  for (const Cell& cell : cells_) out.push_back(cell.centroid());
  return out;
}

bool VoxelGrid::has_centroid_near(const Eigen::Vector3f& p, float radius_m) const {
  // Points outside the padded bounding box cannot have a centroid near: no hashing at all.
  if ((p.array() < box_.min.array() - radius_m).any() || (p.array() > box_.max.array() + radius_m).any()) return false;
  const float r2 = radius_m * radius_m;
  const auto i0 = static_cast<std::int64_t>(std::floor(p.x() / voxel_));
  const auto j0 = static_cast<std::int64_t>(std::floor(p.y() / voxel_));
  const auto k0 = static_cast<std::int64_t>(std::floor(p.z() / voxel_));
  const std::int32_t own = find(pack(i0, j0, k0));
  if (own >= 0 && (cells_[static_cast<size_t>(own)].centroid() - p).squaredNorm() <= r2) return true;
  const int reach = static_cast<int>(std::ceil(radius_m / voxel_));
  // Cells whose box is farther than the radius from p cannot hold a near centroid: skipping them
  // saves most of the 5^3 look-ups when the radius exceeds the voxel size.
  const Eigen::Vector3f f(p.x() / voxel_ - static_cast<float>(i0), p.y() / voxel_ - static_cast<float>(j0),
                          p.z() / voxel_ - static_cast<float>(k0));
  auto gap = [](int d, float frac) { return d > 0 ? static_cast<float>(d) - frac : d < 0 ? frac - static_cast<float>(d) - 1.0f : 0.0f; };
  const float r2_cells = r2 / (voxel_ * voxel_);
  for (int di = -reach; di <= reach; ++di) {
    const float gi = gap(di, f.x());
    for (int dj = -reach; dj <= reach; ++dj) {
      const float gj = gap(dj, f.y());
      if (gi * gi + gj * gj > r2_cells) continue;
      for (int dk = -reach; dk <= reach; ++dk) {
        if (di == 0 && dj == 0 && dk == 0) continue;
        const float gk = gap(dk, f.z());
        if (gi * gi + gj * gj + gk * gk > r2_cells) continue;
        const std::int32_t c = find(pack(i0 + di, j0 + dj, k0 + dk));
        if (c >= 0 && (cells_[static_cast<size_t>(c)].centroid() - p).squaredNorm() <= r2) return true;
      }
    }
  }
  return false;
}

void VoxelGrid::centroids_near(const Eigen::Vector3f& p, float radius_m, Cloud& out) const {
  const float r2 = radius_m * radius_m;
  const int reach = static_cast<int>(std::ceil(radius_m / voxel_));
  const auto i0 = static_cast<std::int64_t>(std::floor(p.x() / voxel_));
  const auto j0 = static_cast<std::int64_t>(std::floor(p.y() / voxel_));
  const auto k0 = static_cast<std::int64_t>(std::floor(p.z() / voxel_));
  for (int di = -reach; di <= reach; ++di)
    for (int dj = -reach; dj <= reach; ++dj)
      for (int dk = -reach; dk <= reach; ++dk) {
        const std::int32_t c = find(pack(i0 + di, j0 + dj, k0 + dk));
        if (c < 0) continue;
        const Eigen::Vector3f q = cells_[static_cast<size_t>(c)].centroid();
        if ((q - p).squaredNorm() <= r2) out.push_back(q);
      }
}

std::int32_t VoxelGrid::insert_key_of(const Eigen::Vector3f& p) {
  const std::uint64_t key = key_of(p);
  const size_t before = cells_.size();
  find_or_insert(key);
  return cells_.size() > before ? static_cast<std::int32_t>(before) : find(key);
}

void VoxelGrid::neighbour_cells(const Eigen::Vector3f& p, std::vector<std::int32_t>& out) const {
  out.clear();
  const auto i0 = static_cast<std::int64_t>(std::floor(p.x() / voxel_));
  const auto j0 = static_cast<std::int64_t>(std::floor(p.y() / voxel_));
  const auto k0 = static_cast<std::int64_t>(std::floor(p.z() / voxel_));
  for (int di = -1; di <= 1; ++di)
    for (int dj = -1; dj <= 1; ++dj)
      for (int dk = -1; dk <= 1; ++dk) {
        const std::int32_t c = find(pack(i0 + di, j0 + dj, k0 + dk));
        if (c >= 0) out.push_back(c);
      }
}

double VoxelGrid::near_fraction(const Cloud& points, float radius_m) const {
  if (points.empty() || cells_.empty()) return 0.0;
  size_t near = 0;
  for (const auto& p : points) near += has_centroid_near(p, radius_m) ? 1 : 0;
  return static_cast<double>(near) / static_cast<double>(points.size());
}

void non_isolated_centroids(const VoxelGrid& grid, int min_neighbours, Cloud& out) {
  out.clear();
  out.reserve(grid.cells_.size());
  constexpr std::int64_t kOffset = 1 << 20, kMask = (1 << 21) - 1;
  for (const auto& cell : grid.cells_) {
    const std::int64_t i0 = static_cast<std::int64_t>(cell.key >> 42) - kOffset;
    const std::int64_t j0 = static_cast<std::int64_t>((cell.key >> 21) & kMask) - kOffset;
    const std::int64_t k0 = static_cast<std::int64_t>(cell.key & kMask) - kOffset;
    int found = 0;
    for (int di = -1; di <= 1 && found < min_neighbours; ++di)
      for (int dj = -1; dj <= 1 && found < min_neighbours; ++dj)
        for (int dk = -1; dk <= 1 && found < min_neighbours; ++dk)
          if ((di || dj || dk) && grid.find(VoxelGrid::pack(i0 + di, j0 + dj, k0 + dk)) >= 0) ++found;
    if (found >= min_neighbours) out.push_back(cell.centroid());
  }
}

void VoxelGrid::reserve(size_t cells) {
  size_t capacity = 64;
  while (capacity < 2 * cells) capacity *= 2;
  if (capacity > slot_keys_.size()) {
    cells_.reserve(cells);
    rehash(capacity);
  }
}

Cloud voxel_downsample(const Cloud& cloud, float voxel_m) {
  VoxelGrid grid(voxel_m);
  Cloud out;
  voxel_downsample(cloud, voxel_m, grid, out);
  return out;
}

void voxel_downsample(const Cloud& cloud, float voxel_m, VoxelGrid& grid, Cloud& out) {
  grid.reset(voxel_m);
  grid.reserve(cloud.size() / 2);
  grid.add(cloud);
  out.clear();
  out.reserve(grid.size());
  for (const auto& cell : grid.cells_) out.push_back(cell.centroid());
}

namespace {

// Keeps the points whose mean neighbour distance is within mean + std_mul * stddev (PCL's rule),
// and never one within twice the mean: edges and corners of a voxelised surface reach about 1.5x
// the mean, and eating them would shrink the envelopes.
Cloud keep_by_statistic(const Cloud& cloud, const std::vector<double>& mean_dist, double std_mul) {
  double sum = 0.0, sq = 0.0;
  for (double d : mean_dist) sum += d, sq += d * d;
  const double n = static_cast<double>(mean_dist.size());
  const double mean = sum / n;
  const double stddev = std::sqrt(std::max(0.0, (sq - sum * sum / n) / std::max(1.0, n - 1.0)));
  const double limit = std::max(mean + std_mul * stddev, 2.0 * mean);
  Cloud out;
  out.reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i)
    if (mean_dist[i] <= limit) out.push_back(cloud[i]);
  return out;
}

}  // namespace

Cloud remove_statistical_outliers(const Cloud& cloud, int k, double std_mul, float search_radius_m) {
  OutlierWorkspace ws;
  return remove_statistical_outliers(cloud, k, std_mul, search_radius_m, ws);
}

Cloud remove_statistical_outliers(const Cloud& cloud, int k, double std_mul, float search_radius_m, OutlierWorkspace& ws) {
  if (static_cast<int>(cloud.size()) <= k || k <= 0) return cloud;
  // Points bucketed by cell of size radius (a VoxelGrid of points would merge them): counting sort
  // by cell, then the 27 cells around a point hold every neighbour within the radius.
  ws.cells.reset(search_radius_m);
  ws.cells.reserve(cloud.size());
  ws.cell_of.resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) ws.cell_of[i] = ws.cells.insert_key_of(cloud[i]);
  ws.start.assign(ws.cells.size() + 1, 0);
  ws.order.resize(cloud.size());
  for (std::int32_t c : ws.cell_of) ++ws.start[static_cast<size_t>(c) + 1];
  for (size_t c = 0; c < ws.cells.size(); ++c) ws.start[c + 1] += ws.start[c];
  ws.fill.assign(ws.start.begin(), ws.start.end() - 1);
  for (size_t i = 0; i < cloud.size(); ++i) ws.order[ws.fill[static_cast<size_t>(ws.cell_of[i])]++] = static_cast<std::uint32_t>(i);

  // Cell by cell: the 27 neighbour cells are looked up once per cell, their points copied into a
  // contiguous structure of arrays, and the distances of each point of the cell to all of them
  // computed in one vectorisable loop before the k smallest are picked.
  const float r2 = search_radius_m * search_radius_m;
  ws.mean_dist.resize(cloud.size());
  const int kk = std::min(k, 64);
  for (size_t c = 0; c < ws.cells.size(); ++c) {
    const std::uint32_t first = ws.start[c], last = ws.start[c + 1];
    if (first == last) continue;
    ws.cells.neighbour_cells(cloud[ws.order[first]], ws.neighbours);
    ws.cand_x.clear(), ws.cand_y.clear(), ws.cand_z.clear();
    size_t own_offset = 0;
    for (std::int32_t n : ws.neighbours) {
      if (static_cast<size_t>(n) == c) own_offset = ws.cand_x.size();
      for (std::uint32_t e = ws.start[static_cast<size_t>(n)]; e < ws.start[static_cast<size_t>(n) + 1]; ++e) {
        const Eigen::Vector3f& q = cloud[ws.order[e]];
        ws.cand_x.push_back(q.x()), ws.cand_y.push_back(q.y()), ws.cand_z.push_back(q.z());
      }
    }
    const size_t m = ws.cand_x.size();
    ws.cand_d2.resize(m);
    ws.cand_near.resize(m);
    float* near = ws.cand_near.data();
    const float* cx = ws.cand_x.data();
    const float* cy = ws.cand_y.data();
    const float* cz = ws.cand_z.data();
    float* d2 = ws.cand_d2.data();
    for (std::uint32_t e = first; e < last; ++e) {
      const std::uint32_t i = ws.order[e];
      const float px = cloud[i].x(), py = cloud[i].y(), pz = cloud[i].z();
      for (size_t j = 0; j < m; ++j) {
        const float dx = cx[j] - px, dy = cy[j] - py, dz = cz[j] - pz;
        d2[j] = dx * dx + dy * dy + dz * dz;
      }
      d2[own_offset + (e - first)] = r2;   // the point itself (its own cell's points are in order)
      // The k smallest squared distances: those within the radius, compacted without branches,
      // then partially sorted; unseen neighbours are at least the radius away.
      size_t n = 0;
      for (size_t j = 0; j < m; ++j) {
        near[n] = d2[j];
        n += d2[j] < r2 ? 1 : 0;
      }
      const size_t used = std::min(n, static_cast<size_t>(kk));
      if (n > used) std::nth_element(near, near + used - 1, near + n);
      double sum = static_cast<double>(kk - static_cast<int>(used)) * search_radius_m;
      for (size_t q = 0; q < used; ++q) sum += std::sqrt(static_cast<double>(near[q]));
      ws.mean_dist[i] = sum / kk;
    }
  }
  return keep_by_statistic(cloud, ws.mean_dist, std_mul);
}

Cloud remove_statistical_outliers_pcl(const Cloud& cloud, int k, double std_mul) {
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
