// Interface between perception and the envelope stage: something that turns one object part's
// points into a superquadric that encloses them. The ground-truth path uses a bounding fitter;
// perception provides a Ceres least-squares fitter (src/perception/superquadric_fit.h).
#pragma once

#include <Eigen/Core>

#include <vector>

#include "geometry/superquadric.h"

namespace semsafe::envelopes {

using PointSet = std::vector<Eigen::Vector3d>;   // world frame, m

class EnvelopeFitter {
 public:
  virtual ~EnvelopeFitter() = default;
  // Contract (conservative): every input point p satisfies result.inside_outside(p) <= 1 after the
  // result has been grown by margin_m, i.e. the envelope encloses the points with that margin.
  // Throws std::invalid_argument for fewer than 4 points or non-finite coordinates.
  virtual geometry::Superquadric fit(const PointSet& points, double margin_m) const = 0;
};

}  // namespace semsafe::envelopes
