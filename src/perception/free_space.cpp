#include "perception/free_space.h"

#include <algorithm>
#include <cmath>

namespace semsafe::perception {

SeenThrough::SeenThrough(const std::vector<Eigen::Vector3d>& surface, const Viewpoints& cameras, double cell_m,
                         int max_cameras)
    : cell_m_(cell_m) {
  if (surface.empty() || cameras.empty() || max_cameras <= 0 || !(cell_m > 0.0)) return;
  lo_ = Eigen::Vector3d::Constant(1e300), hi_ = Eigen::Vector3d::Constant(-1e300);
  for (const auto& p : surface) lo_ = lo_.cwiseMin(p), hi_ = hi_.cwiseMax(p);
  lo_.array() -= cell_m, hi_.array() += cell_m;
  // A dense grid: an object's box at 2 cm is at most a few hundred thousand cells, and ray marching
  // is the split's hot loop. Coarser cells for a box too large for that (coarser only blocks more
  // rays, so less space counts as seen empty).
  for (;; cell_m_ *= 2.0) {
    for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, static_cast<int>(std::ceil((hi_[a] - lo_[a]) / cell_m_)));
    if (static_cast<double>(dims_[0]) * dims_[1] * dims_[2] <= 2e7) break;
  }
  cells_.assign(static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2], 0);
  for (const auto& p : surface) {
    const Eigen::Vector3i c = ((p - lo_) / cell_m_).cast<int>().cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones());
    cells_[(static_cast<size_t>(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0]] = 1;
  }
  const size_t n = cameras.size(), keep = std::min<size_t>(n, static_cast<size_t>(max_cameras));
  for (size_t i = 0; i < keep; ++i) cameras_.push_back(cameras[i * n / keep]);
}

bool SeenThrough::occupied(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d f = (x - lo_) / cell_m_;
  for (int a = 0; a < 3; ++a)
    if (!(f[a] >= 0.0) || f[a] >= dims_[a]) return false;
  const Eigen::Vector3i c = f.cast<int>();
  return cells_[(static_cast<size_t>(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0]] != 0;
}

bool SeenThrough::hits(const Eigen::Vector3d& from, const Eigen::Vector3d& dir, double t0, double t1) const {
  // Only the part of the ray inside the grid can meet the surface.
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dir[a]) < 1e-12) {
      if (from[a] < lo_[a] || from[a] > hi_[a]) return false;
      continue;
    }
    double ta = (lo_[a] - from[a]) / dir[a], tb = (hi_[a] - from[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  }
  const double step = 0.5 * cell_m_;
  for (double t = t0; t <= t1; t += step)
    if (occupied(from + t * dir)) return true;
  return false;
}

bool SeenThrough::seen_empty(const Eigen::Vector3d& x) const {
  if (cells_.empty() || occupied(x)) return false;
  for (const auto& c : cameras_) {
    const Eigen::Vector3d d = x - c;
    const double range = d.norm();
    if (!(range > cell_m_)) continue;
    const Eigen::Vector3d dir = d / range;
    if (hits(c, dir, 0.0, range - cell_m_)) continue;     // the surface is in front of x
    if (hits(c, dir, range + cell_m_, 1e300)) return true;  // and behind it: x was seen through
  }
  return false;
}

}  // namespace semsafe::perception
