// BoundingSuperquadricFitter: a box-like superquadric that encloses a point set with a margin,
// conservative by construction (no optimisation that could leave a point outside). Used for the
// ground-truth envelopes and as the fallback when perception's least-squares fit fails.
#pragma once

#include "envelopes/envelope_fitter.h"

namespace semsafe::envelopes {

enum class FitFrame {
  kBest,           // the smallest-volume result of the three frames below
  kAxisAligned,    // world axes
  kGravityYaw,     // z up, x/y the principal axes of the points' horizontal spread
  kPrincipal,      // full 3-D principal axes of the points
};

struct BoundingFitSettings {
  double eps1 = 0.25;                 // box-like exponents (g ~ |t/a|^8 along an axis)
  double eps2 = 0.25;
  FitFrame frame = FitFrame::kBest;
  double min_half_extent_m = 0.005;   // flat or line-like point sets still give a solid
};

// Construction, for one frame R: every point p is replaced by the 26 points p + m/rho * d
// (d: the unit vectors towards the faces, edges and corners of a cube; rho = 0.88645 is the
// inradius of their convex hull, so the hull holds the ball of radius m around p). The box of
// these points in frame R gives centre and half-extents a0; then the scales are a0 * s with
// s = max g(x; a0)^(eps1/2) over the points, the exact factor that brings the largest g to 1
// (g(x; s a) = s^(-2/eps1) g(x; a)). Superquadrics with eps <= 2 are convex, so the result holds
// every ball of radius margin_m around an input point.
class BoundingSuperquadricFitter : public EnvelopeFitter {
 public:
  explicit BoundingSuperquadricFitter(BoundingFitSettings settings = {});
  geometry::Superquadric fit(const PointSet& points, double margin_m) const override;
  const BoundingFitSettings& settings() const { return settings_; }

 private:
  geometry::Superquadric fit_in_frame(const PointSet& points, double reach, const Eigen::Matrix3d& frame) const;
  BoundingFitSettings settings_;
};

}  // namespace semsafe::envelopes
