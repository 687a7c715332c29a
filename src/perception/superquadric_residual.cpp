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

RadialResiduals::RadialResiduals(std::vector<Eigen::Vector3d> points_start_frame, double huber_m, double eps_lo,
                                 double eps_hi)
    : q_(std::move(points_start_frame)), huber_(huber_m), eps_lo_(eps_lo), eps_hi_(eps_hi) {
  set_num_residuals(static_cast<int>(q_.size()));
  *mutable_parameter_block_sizes() = {3, 3, 3, 2};
}

double RadialResiduals::eps_of(double theta) const {
  return eps_lo_ + (eps_hi_ - eps_lo_) / (1.0 + std::exp(-theta));
}

double RadialResiduals::theta_of(double eps) const {
  const double span = eps_hi_ - eps_lo_;
  const double x = std::clamp((eps - eps_lo_) / span, 1e-6, 1.0 - 1e-6);
  return std::log(x / (1.0 - x));
}

bool RadialResiduals::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> c(parameters[0]), w(parameters[1]), alpha(parameters[2]);
  const Eigen::Vector3d a = alpha.array().exp();
  const double e1 = eps_of(parameters[3][0]), e2 = eps_of(parameters[3][1]);
  // d eps / d theta of the scaled sigmoid.
  const double de1 = (e1 - eps_lo_) * (eps_hi_ - e1) / (eps_hi_ - eps_lo_);
  const double de2 = (e2 - eps_lo_) * (eps_hi_ - e2) / (eps_hi_ - eps_lo_);
  if (!a.allFinite() || !(a.minCoeff() > 0)) return false;
  const Eigen::Matrix3d R = rotation(w);
  const Eigen::Matrix3d Jr = right_jacobian(w);
  constexpr double kTiny = 1e-12;
  const bool want_jac = jacobians != nullptr;

  for (size_t i = 0; i < q_.size(); ++i) {
    const Eigen::Vector3d t = R.transpose() * (q_[i] - c);
    Eigen::Vector3d s;
    for (int k = 0; k < 3; ++k) s(k) = t(k) * t(k) / (a(k) * a(k)) + kTiny;
    // exp/log instead of pow: the logs are needed for the exponent derivatives anyway.
    const double L0 = std::log(s(0)), L1 = std::log(s(1)), L2 = std::log(s(2));
    const double P1 = std::exp(L0 / e2), P2 = std::exp(L1 / e2);
    const double A = P1 + P2;
    const double lnA = std::log(A);
    const double B = std::exp(lnA * e2 / e1);
    const double C = std::exp(L2 / e1);
    const double g = B + C;
    const double lng = std::log(g);
    const double F = std::exp(lng * e1 / 2.0);
    const double n = std::sqrt(t.squaredNorm() + kTiny);
    const double r = n * (1.0 - 1.0 / F);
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

    const double dr_dF = n / (F * F);
    const double dF_dg = 0.5 * e1 * F / g;
    const double dB_dA = (e2 / e1) * B / A;
    Eigen::Vector3d dg_ds;
    dg_ds(0) = dB_dA * P1 / (e2 * s(0));
    dg_ds(1) = dB_dA * P2 / (e2 * s(1));
    dg_ds(2) = C / (e1 * s(2));
    Eigen::Vector3d dr_dt, dr_da;
    for (int k = 0; k < 3; ++k) {
      const double dr_ds = dr_dF * dF_dg * dg_ds(k);
      dr_dt(k) = dr_ds * 2.0 * t(k) / (a(k) * a(k)) + (1.0 - 1.0 / F) * t(k) / n;
      dr_da(k) = dr_ds * (-2.0 * (s(k) - kTiny) / a(k)) * a(k);   // per unit of alpha
    }
    const double dg_de1 = -B * lnA * e2 / (e1 * e1) - C * L2 / (e1 * e1);
    const double dA_de2 = -(P1 * L0 + P2 * L1) / (e2 * e2);
    const double dB_de2 = B * (lnA / e1 + (e2 / e1) * dA_de2 / A);
    const double dF_de1 = F * (0.5 * lng + 0.5 * e1 * dg_de1 / g);
    const double dF_de2 = dF_dg * dB_de2;

    const Eigen::RowVector3d dt_row = drr * dr_dt.transpose();
    if (jacobians[0]) Eigen::Map<Eigen::RowVector3d>(jacobians[0] + 3 * i) = -dt_row * R.transpose();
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
