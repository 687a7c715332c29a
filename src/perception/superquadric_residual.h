// The surface-distance residuals of a superquadric fit with analytic derivatives, as one Ceres
// cost function over all points (autodiff through pow() per point was 10x too slow for 10 ms/object).
// Exposed for the derivative test; the fitter is the only other user.
#pragma once

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include <vector>

namespace semsafe::perception::detail {

// Box bounds of the fitted parameters, in the start (principal-axes) frame. They keep the fit near
// the observed points: a partial view (one face of a box) is fitted equally well by a huge shape
// that has that face on its surface, and only bounds rule that out.
struct FitBounds {
  Eigen::Vector3d center_lo, center_hi;   // m
  Eigen::Vector3d scale_lo, scale_hi;     // m, > 0
  double eps_lo = 0.1, eps_hi = 1.0;
};

// value = lo + (hi - lo) sigmoid(x): bounded parameters without Ceres' bounded trust region (whose
// projected line search cost 4x the whole unbounded solve).
double squash(double lo, double hi, double x);
double unsquash(double lo, double hi, double value);   // value clamped strictly inside (lo, hi)

// Parameter blocks: gamma (3, centre logits), w (3, rotation vector: R = exp([w]x), body axes in
// the start frame), alpha (3, half-extent logits), theta (2, eps1 and eps2 logits). Point q (start
// frame) has t = R^T (q - c) and residual rho(w_q (F(t) - 1)) with F = g^(eps1/2) (degree-1
// homogeneous) and w_q = 1/|grad F| frozen per solve (set_weights): the first-order Euclidean
// distance to the surface. The radial distance |t| (1 - 1/F) was tried first: along a thin slab's
// face it inflates tiny normal offsets into large residuals. rho is the square-root Huber map, so
// the sum of squares is the Huber loss of the distances.
class SurfaceResiduals : public ceres::CostFunction {
 public:
  SurfaceResiduals(std::vector<Eigen::Vector3d> points_start_frame, double huber_m, const FitBounds& bounds);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const FitBounds& bounds() const { return bounds_; }
  // 1/|grad F| at each point for the given parameters, and the weights to use (empty: all 1).
  std::vector<double> gradient_weights(double const* const* parameters) const;
  void set_weights(std::vector<double> weights) { weights_ = std::move(weights); }

 private:
  // Per point, the powers of one evaluation: Ceres evaluates the cost at a candidate and, when the
  // step is taken, the Jacobian at the same parameters; the second evaluation reuses them (the same
  // numbers, half the exp/log calls).
  struct PointTerms {
    Eigen::Vector3d t, s;
    double L0, L1, L2, P1, P2, A, lnA, B, C, g, lng, F;
  };
  void compute_terms(const Eigen::Matrix3d& R, const Eigen::Vector3d& c, const Eigen::Vector3d& a, double e1,
                     double e2) const;

  std::vector<Eigen::Vector3d> q_;
  double huber_;
  FitBounds bounds_;
  std::vector<double> weights_;
  mutable std::vector<PointTerms> terms_;
  mutable double terms_params_[11] = {};   // gamma, w, alpha, theta of terms_
  mutable bool terms_valid_ = false;
};

}  // namespace semsafe::perception::detail
