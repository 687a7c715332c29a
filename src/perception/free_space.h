// Free-space evidence for the part split: which points of space the cameras that saw an object saw
// through, i.e. lie on a ray from one of those cameras that reaches the object's observed surface
// behind them without crossing it first. A split may give up only space seen empty this way: what
// no camera saw through (the inside of a box of which only some faces were seen) may be solid.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace semsafe::perception {

using Viewpoints = std::vector<Eigen::Vector3d>;   // camera centres, world frame, m

class SeenThrough {
 public:
  // `surface`: the object's observed points; `cameras`: the centres of the cameras that saw it (at
  // most max_cameras of them are used, evenly spread over the list); cell_m: the resolution at which
  // the surface blocks and ends rays (coarser than the fused voxels, so a face has no holes).
  SeenThrough(const std::vector<Eigen::Vector3d>& surface, const Viewpoints& cameras, double cell_m = 0.02,
              int max_cameras = 32);
  bool has_cameras() const { return !cameras_.empty(); }
  // x is not on the surface (its cell is empty) and some camera's ray through x reaches a surface
  // cell more than a cell beyond x with no surface cell on the way to x.
  bool seen_empty(const Eigen::Vector3d& x) const;

 private:
  bool occupied(const Eigen::Vector3d& x) const;
  // First surface cell on the ray from `from` along unit `dir` between t0 and t1 (m), if any.
  bool hits(const Eigen::Vector3d& from, const Eigen::Vector3d& dir, double t0, double t1) const;
  double cell_m_;
  Eigen::Vector3d lo_, hi_;   // grid bounds (surface bounds padded by a cell)
  Eigen::Vector3i dims_;
  std::vector<char> cells_;
  Viewpoints cameras_;
};

}  // namespace semsafe::perception
