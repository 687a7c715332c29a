// The radial-distance residuals of a superquadric fit with analytic derivatives, as one Ceres
// cost function over all points (autodiff through pow() per point was 10x too slow for 10 ms/object).
// Exposed for the derivative test; the fitter is the only other user.
#pragma once

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include <vector>

namespace semsafe::perception::detail {

// Parameter blocks: c (3, centre in the start frame), w (3, rotation vector: R = exp([w]x), body
// axes in the start frame), alpha (3, a = exp(alpha) half-extents), theta (2, eps_j = lo + (hi - lo)
// sigmoid(theta_j)). The bounds live in the parametrisation because Ceres' bounded trust region
// adds a projected line search that cost 4x the whole unbounded solve. Point q (start frame) has
// t = R^T (q - c) and residual rho(|t| (1 - g(t)^(-eps1/2))), rho the square-root Huber map so that
// the sum of squares equals the Huber loss of the radial distances.
class RadialResiduals : public ceres::CostFunction {
 public:
  RadialResiduals(std::vector<Eigen::Vector3d> points_start_frame, double huber_m, double eps_lo, double eps_hi);
  double eps_of(double theta) const;
  double theta_of(double eps) const;   // inverse of eps_of, eps clamped inside (lo, hi)
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  std::vector<Eigen::Vector3d> q_;
  double huber_, eps_lo_, eps_hi_;
};

}  // namespace semsafe::perception::detail
