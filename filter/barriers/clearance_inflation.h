// A superquadric grown so that it contains the Minkowski sum of the original with a ball of
// radius r: a sphere of radius r is clear of the original wherever its centre is outside the
// result. Superquadric::inflated(r) alone is exact only along the body axes (for elongated
// rounded shapes the sum bulges out of it), so the growth is increased until densely sampled
// offset-surface points p + r n are inside; a 2% allowance covers the gaps between samples.
#pragma once

#include "geometry/superquadric.h"

#include <vector>

namespace semsafe::filter {

// Returns s.inflated(k * r) with the smallest sampled k >= 1 (r >= 0, m; s.valid()).
geometry::Superquadric inflate_for_clearance(const geometry::Superquadric& s, double r);

// The same for one superquadric and many radii (a link's spheres): the surface samples and their
// normals, which do not depend on r, are computed once.
class ClearanceInflator {
 public:
  explicit ClearanceInflator(const geometry::Superquadric& s);   // s.valid()
  geometry::Superquadric inflate(double r) const;                 // == inflate_for_clearance(s, r)

 private:
  std::vector<Eigen::Vector3d> offset_surface(double r) const;   // points p + r n

  geometry::Superquadric s_;
  std::vector<Eigen::Vector3d> surface_, gradient_;   // surface samples p and dg/dx there
  std::vector<double> gradient_norm_;
};

}  // namespace semsafe::filter
