// Superquadric envelopes for object clouds (section IV-B): a Levenberg-Marquardt fit with Ceres of
// pose, half-extents and shape exponents on a first-order surface distance with a robust loss,
// followed by the conservative growth that makes the result enclose every input point.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "envelopes/envelope_fitter.h"
#include "geometry/superquadric.h"

namespace semsafe::perception {

struct SuperquadricFitOptions {
  int max_fit_points = 200;        // a seeded random subset is fitted; the growth uses every point
  int max_iterations = 40;
  // eps <= 1 keeps the envelope between a box and an ellipsoid: convex and never pinched (eps in
  // (1, 2] gives octahedron-like shapes that cut into box corners).
  double eps_min = 0.1, eps_max = 1.0;
  double scale_min_m = 0.002, scale_max_m = 10.0;
  double huber_m = 0.004;          // robust loss scale on the distance residual, m
  // Bounds relative to the points' principal-axes box (half-extents h, centre m): centre within
  // m +- (center_bound_ratio h + slack), half-extents up to scale_bound_ratio h + slack.
  double center_bound_ratio = 0.5, scale_bound_ratio = 1.3, bound_slack_m = 0.005;
  bool try_all_axes = true;        // also start with the superquadric z axis on each principal axis
  int trial_iterations = 8;        // LM iterations of each start before the best is refined
  // Large flat parts (a table top, a counter) and slender ones (a string, a table leg) are fitted
  // as their principal-axes box (eps_min) without LM: large flat when the two larger half-extents
  // are >= box_min_half_extent_m and the smallest <= box_max_flatness times the middle one (0
  // disables); slender when the two smaller are <= box_max_slenderness times the largest (0
  // disables): the LM fit of a nearly one-dimensional cloud is ill-posed.
  double box_min_half_extent_m = 0.25;
  double box_max_flatness = 0.25;
  double box_max_slenderness = 0.25;
  std::uint64_t seed = 0;
};

struct SuperquadricFit {
  geometry::Superquadric raw;        // the least-squares fit
  geometry::Superquadric enclosing;  // raw grown (scale *= s or scale += d, the smaller) until every point is inside
  geometry::Superquadric envelope;   // enclosing.inflated(margin_m): what the filter should use
  double growth_factor = 1.0;        // largest enclosing.scale / raw.scale over the axes, >= 1
  double max_growth_m = 0.0;         // largest half-extent increase from raw to enclosing, m
  double rms_residual_m = 0.0;       // RMS radial distance of the fitted points to raw, m (a bound on the Euclidean one)
  int iterations = 0;                // LM iterations of the chosen start (0 for a box fit)
  bool box_fit = false;              // raw is the principal-axes box (large flat or slender part), not an LM fit
};

// Throws std::invalid_argument for fewer than 4 points, non-finite coordinates or a negative margin.
SuperquadricFit fit_superquadric(const std::vector<Eigen::Vector3d>& points, double margin_m,
                                 const SuperquadricFitOptions& options = {});

// The Ceres fitter behind the envelope stage's interface. Contract: every input point p satisfies
// result.inside_outside(p) <= 1, and the result is the enclosing fit inflated by margin_m.
class CeresSuperquadricFitter : public envelopes::EnvelopeFitter {
 public:
  explicit CeresSuperquadricFitter(SuperquadricFitOptions options = {}) : options_(options) {}
  geometry::Superquadric fit(const envelopes::PointSet& points, double margin_m) const override;
  SuperquadricFit fit_with_report(const envelopes::PointSet& points, double margin_m) const;

 private:
  SuperquadricFitOptions options_;
};

// Radial distance |t| (1 - g(t)^(-eps1/2)) of x to sq's surface along the ray from its centre, m;
// positive outside. The homogeneity g(t/s) = s^(-2/eps1) g(t) makes g^(eps1/2) a scale factor.
double radial_distance(const geometry::Superquadric& sq, const Eigen::Vector3d& x);
// g(x)^(eps1/2): the uniform factor by which sq's half-extents must grow to put x on the surface.
double scale_factor_to_contain(const geometry::Superquadric& sq, const Eigen::Vector3d& x);

}  // namespace semsafe::perception
