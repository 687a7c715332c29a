// A superquadric grown so that it contains the Minkowski sum of the original with a ball of
// radius r: a sphere of radius r is clear of the original wherever its centre is outside the
// result. Superquadric::inflated(r) alone is exact only along the body axes (for elongated
// rounded shapes the sum bulges out of it), so the growth is increased until densely sampled
// offset-surface points p + r n are inside; a 2% allowance covers the gaps between samples.
#pragma once

#include "geometry/superquadric.h"

namespace semsafe::filter {

// Returns s.inflated(k * r) with the smallest sampled k >= 1 (r >= 0, m; s.valid()).
geometry::Superquadric inflate_for_clearance(const geometry::Superquadric& s, double r);

}  // namespace semsafe::filter
