#include "perception/superquadric_residual.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace semsafe::perception::detail {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Right Jacobian of SO(3): dR = R [J_r(w) dw]x.
Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& w) {
  const double th = w.norm();
  const Eigen::Matrix3d W = skew(w);
  if (th < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 6.0;
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(th)) / (th * th) * W + (th - std::sin(th)) / (th * th * th) * W * W;
}

Eigen::Matrix3d rotation(const Eigen::Vector3d& w) {
  const double th = w.norm();
  if (th < 1e-12) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(th, w / th).toRotationMatrix();
}

}  // namespace

double squash(double lo, double hi, double x) { return lo + (hi - lo) / (1.0 + std::exp(-x)); }

double unsquash(double lo, double hi, double value) {
  const double u = std::clamp((value - lo) / (hi - lo), 1e-6, 1.0 - 1e-6);
  return std::log(u / (1.0 - u));
}

namespace {
// d value / d x of squash, from the value.
double squash_slope(double lo, double hi, double value) { return (value - lo) * (hi - value) / (hi - lo); }
}  // namespace

SurfaceResiduals::SurfaceResiduals(std::vector<Eigen::Vector3d> points_start_frame, double huber_m, const FitBounds& bounds)
    : q_(std::move(points_start_frame)), huber_(huber_m), bounds_(bounds) {
  set_num_residuals(static_cast<int>(q_.size()));
  *mutable_parameter_block_sizes() = {3, 3, 3, 2};
}

std::vector<double> SurfaceResiduals::gradient_weights(double const* const* parameters) const {
  const FitBounds& bd = bounds_;
  Eigen::Vector3d c, a;
  for (int k = 0; k < 3; ++k) {
    c(k) = squash(bd.center_lo(k), bd.center_hi(k), parameters[0][k]);
    a(k) = squash(bd.scale_lo(k), bd.scale_hi(k), parameters[2][k]);
  }
  const double e1 = squash(bd.eps_lo, bd.eps_hi, parameters[3][0]), e2 = squash(bd.eps_lo, bd.eps_hi, parameters[3][1]);
  const Eigen::Matrix3d R = rotation(Eigen::Map<const Eigen::Vector3d>(parameters[1]));
  std::vector<double> out(q_.size(), 1.0);
  for (size_t i = 0; i < q_.size(); ++i) {
    // |grad_t F| is homogeneous of degree 0: evaluate on the surface point along the ray, where it
    // is well conditioned, then 1/|grad F| is the local length scale (exact for a box face).
    const Eigen::Vector3d t = R.transpose() * (q_[i] - c);
    const Eigen::Vector3d u = t.cwiseQuotient(a);
    const double m = u.cwiseAbs().maxCoeff();
    if (!(m > 0)) {
      out[i] = a.minCoeff();
      continue;
    }
    const Eigen::Vector3d v = u / m;   // |v| <= 1 componentwise: no overflow
    const Eigen::Vector3d s = v.cwiseProduct(v).array() + 1e-12;
    const double P1 = std::pow(s(0), 1.0 / e2), P2 = std::pow(s(1), 1.0 / e2);
    const double A = P1 + P2, B = std::pow(A, e2 / e1), C = std::pow(s(2), 1.0 / e1), g = B + C;
    const double F = std::pow(g, e1 / 2.0);
    const double dF_dg = 0.5 * e1 * F / g, dB_dA = (e2 / e1) * B / A;
    // d F / d t_k with t_k = a_k v_k (scaled point), chain through s_k = v_k^2.
    Eigen::Vector3d grad;
    grad(0) = dF_dg * dB_dA * P1 / (e2 * s(0)) * 2.0 * v(0) / a(0);
    grad(1) = dF_dg * dB_dA * P2 / (e2 * s(1)) * 2.0 * v(1) / a(1);
    grad(2) = dF_dg * C / (e1 * s(2)) * 2.0 * v(2) / a(2);
    const double norm = grad.norm();
    out[i] = norm > 0 && std::isfinite(norm) ? std::min(1.0 / norm, 10.0 * a.maxCoeff()) : a.minCoeff();
  }
  return out;
}

void SurfaceResiduals::compute_terms(const Eigen::Matrix3d& R, const Eigen::Vector3d& c, const Eigen::Vector3d& a,
                                     double e1, double e2) const {
  constexpr double kTiny = 1e-12;
  terms_.resize(q_.size());
  for (size_t i = 0; i < q_.size(); ++i) {
    PointTerms& pt = terms_[i];
    pt.t = R.transpose() * (q_[i] - c);
    for (int k = 0; k < 3; ++k) pt.s(k) = pt.t(k) * pt.t(k) / (a(k) * a(k)) + kTiny;
    // exp/log instead of pow: the logs are needed for the exponent derivatives anyway.
    pt.L0 = std::log(pt.s(0)), pt.L1 = std::log(pt.s(1)), pt.L2 = std::log(pt.s(2));
    pt.P1 = std::exp(pt.L0 / e2), pt.P2 = std::exp(pt.L1 / e2);
    pt.A = pt.P1 + pt.P2;
    pt.lnA = std::log(pt.A);
    pt.B = std::exp(pt.lnA * e2 / e1);
    pt.C = std::exp(pt.L2 / e1);
    pt.g = pt.B + pt.C;
    pt.lng = std::log(pt.g);
    pt.F = std::exp(pt.lng * e1 / 2.0);
  }
}

bool SurfaceResiduals::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const FitBounds& bd = bounds_;
  const Eigen::Map<const Eigen::Vector3d> w(parameters[1]);
  Eigen::Vector3d c, a, dc, da;
  for (int k = 0; k < 3; ++k) {
    c(k) = squash(bd.center_lo(k), bd.center_hi(k), parameters[0][k]);
    dc(k) = squash_slope(bd.center_lo(k), bd.center_hi(k), c(k));
    a(k) = squash(bd.scale_lo(k), bd.scale_hi(k), parameters[2][k]);
    da(k) = squash_slope(bd.scale_lo(k), bd.scale_hi(k), a(k));
  }
  const double e1 = squash(bd.eps_lo, bd.eps_hi, parameters[3][0]), e2 = squash(bd.eps_lo, bd.eps_hi, parameters[3][1]);
  const double de1 = squash_slope(bd.eps_lo, bd.eps_hi, e1), de2 = squash_slope(bd.eps_lo, bd.eps_hi, e2);
  if (!(a.minCoeff() > 0)) return false;
  const Eigen::Matrix3d R = rotation(w);
  const Eigen::Matrix3d Jr = right_jacobian(w);
  constexpr double kTiny = 1e-12;
  const bool want_jac = jacobians != nullptr;

  double params[11];
  std::copy(parameters[0], parameters[0] + 3, params);
  std::copy(parameters[1], parameters[1] + 3, params + 3);
  std::copy(parameters[2], parameters[2] + 3, params + 6);
  std::copy(parameters[3], parameters[3] + 2, params + 9);
  if (!terms_valid_ || !std::equal(params, params + 11, terms_params_)) {
    compute_terms(R, c, a, e1, e2);
    std::copy(params, params + 11, terms_params_);
    terms_valid_ = true;
  }

  for (size_t i = 0; i < q_.size(); ++i) {
    const PointTerms& pt = terms_[i];
    const Eigen::Vector3d& t = pt.t;
    const Eigen::Vector3d& s = pt.s;
    const double L0 = pt.L0, L1 = pt.L1, L2 = pt.L2, P1 = pt.P1, P2 = pt.P2, A = pt.A, lnA = pt.lnA, B = pt.B,
                 C = pt.C, g = pt.g, lng = pt.lng, F = pt.F;
    // r = (F - 1) / |grad F| (first-order Euclidean distance), with |grad F| frozen in weight_[i].
    const double wgt = weights_.empty() ? 1.0 : weights_[i];
    const double r = wgt * (F - 1.0);
    if (!std::isfinite(r)) return false;

    // Square-root Huber map: r' = r inside, sign(r) sqrt(2 d |r| - d^2) outside; dr'/dr alongside.
    double rr = r, drr = 1.0;
    if (std::abs(r) > huber_) {
      const double root = std::sqrt(2.0 * huber_ * std::abs(r) - huber_ * huber_);
      rr = std::copysign(root, r);
      drr = huber_ / root;
    }
    residuals[i] = rr;
    if (!want_jac) continue;

    const double dF_dg = 0.5 * e1 * F / g;
    const double dB_dA = (e2 / e1) * B / A;
    Eigen::Vector3d dg_ds;
    dg_ds(0) = dB_dA * P1 / (e2 * s(0));
    dg_ds(1) = dB_dA * P2 / (e2 * s(1));
    dg_ds(2) = C / (e1 * s(2));
    const double dr_dF = wgt;
    Eigen::Vector3d dr_dt, dr_da;
    for (int k = 0; k < 3; ++k) {
      const double dr_ds = dr_dF * dF_dg * dg_ds(k);
      dr_dt(k) = dr_ds * 2.0 * t(k) / (a(k) * a(k));
      dr_da(k) = dr_ds * (-2.0 * (s(k) - kTiny) / a(k)) * da(k);   // per unit of alpha
    }
    const double dg_de1 = -B * lnA * e2 / (e1 * e1) - C * L2 / (e1 * e1);
    const double dA_de2 = -(P1 * L0 + P2 * L1) / (e2 * e2);
    const double dB_de2 = B * (lnA / e1 + (e2 / e1) * dA_de2 / A);
    const double dF_de1 = F * (0.5 * lng + 0.5 * e1 * dg_de1 / g);
    const double dF_de2 = dF_dg * dB_de2;

    const Eigen::RowVector3d dt_row = drr * dr_dt.transpose();
    if (jacobians[0])
      Eigen::Map<Eigen::RowVector3d>(jacobians[0] + 3 * i) = (-dt_row * R.transpose()).cwiseProduct(dc.transpose());
    if (jacobians[1]) Eigen::Map<Eigen::RowVector3d>(jacobians[1] + 3 * i) = dt_row * skew(t) * Jr;
    if (jacobians[2]) Eigen::Map<Eigen::RowVector3d>(jacobians[2] + 3 * i) = drr * dr_da.transpose();
    if (jacobians[3]) {
      jacobians[3][2 * i] = drr * dr_dF * dF_de1 * de1;
      jacobians[3][2 * i + 1] = drr * dr_dF * dF_de2 * de2;
    }
  }
  return true;
}

}  // namespace semsafe::perception::detail
