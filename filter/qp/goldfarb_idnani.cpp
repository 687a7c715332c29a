#include "filter/qp/goldfarb_idnani.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace semsafe::qp::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Pivots of H below this fraction of its largest diagonal entry mean "not positive definite":
// beyond a condition number of about 1e14 the multipliers would carry no correct digit.
constexpr double kRelativePivotTol = 1e-14;
// Squared row norms outside this range take the overflow- and underflow-safe path.
constexpr double kTinyNorm2 = 1e-280;
constexpr double kHugeNorm2 = 1e280;

double dot(const double* a, const double* b, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

GiOutcome failure(QpStatus status, const char* detail, int index) {
  GiOutcome out;
  out.status = status;
  out.detail = detail;
  out.detail_index = index;
  return out;
}

}  // namespace

void GoldfarbIdnani::reserve(int n_max, int m_max) {
  if (n_max <= n_max_ && m_max <= m_max_) return;
  n_max_ = std::max(n_max, n_max_);
  m_max_ = std::max(m_max, m_max_);
  const Eigen::Index n = n_max_;
  const Eigen::Index total = static_cast<Eigen::Index>(n_max_) + m_max_;
  factor_.reserve(n_max_);
  normals_.setZero(n * m_max_);
  inv_norm_.setZero(m_max_);
  values_.setZero(total);
  slack_.setZero(total);
  blocked_.setZero(total);
  normal_.setZero(n);
  lower_.setZero(total);
  upper_.setZero(total);
  state_.setZero(total);
  is_equality_.setZero(total);
  x_.setZero(n);
  x_unconstrained_.setZero(n);
  z_.setZero(n);
  d_.setZero(n);
  r_.setZero(n);
  u_.setZero(n);
  active_.setZero(n);
  // The remembered active set survives a growth of the workspace.
  Eigen::VectorXi old_active = warm_active_;
  Eigen::Matrix<std::int8_t, Eigen::Dynamic, 1> old_sign = warm_sign_;
  warm_active_.setZero(n);
  warm_sign_.setZero(n);
  for (int k = 0; k < warm_count_; ++k) {
    warm_active_[k] = old_active[k];
    warm_sign_[k] = old_sign[k];
  }
}

GiOutcome GoldfarbIdnani::load(const QpProblem& problem) {
  n_ = problem.num_vars();
  m_ = problem.num_rows();
  reserve(n_, m_);
  iterations_ = 0;
  if (!factor_.factorize(problem.H, n_, kRelativePivotTol)) {
    return failure(QpStatus::kInvalidInput, "H is not positive definite", -1);
  }
  factor_.unconstrained_minimiser(problem.g.data(), x_unconstrained_.data());
  for (int i = 0; i < n_; ++i) x_[i] = x_unconstrained_[i];

  const GiOutcome rows = load_rows(problem);
  if (rows.status != QpStatus::kOptimal) return rows;
  const bool has_lb = problem.lb.size() == n_;
  const bool has_ub = problem.ub.size() == n_;
  for (int j = 0; j < n_; ++j) {
    const int c = m_ + j;
    lower_[c] = has_lb ? problem.lb[j] : -kInf;
    upper_[c] = has_ub ? problem.ub[j] : kInf;
    is_equality_[c] = (lower_[c] == upper_[c]) ? 1 : 0;
    set_state(c, (lower_[c] == -kInf && upper_[c] == kInf) ? kIgnored : kFree);
  }
  return {};
}

GiOutcome GoldfarbIdnani::load_rows(const QpProblem& problem) {
  // Rows become unit normals with bounds divided by the row norm, so that slacks are distances
  // and one tolerance fits rows of any scale. Kept column-major m x n like A, so that the dense
  // passes here and in compute_row_values() are vectorised Eigen kernels on mapped buffers.
  const int m = m_;
  if (m == 0) return {};
  const Eigen::Map<const Eigen::MatrixXd> A(problem.A.data(), m, n_);
  auto inv_norm = inv_norm_.head(m);
  inv_norm = A.rowwise().squaredNorm();
  for (int i = 0; i < m; ++i) {
    const double norm2 = inv_norm[i];
    inv_norm[i] = (norm2 > kTinyNorm2 && norm2 < kHugeNorm2) ? 1.0 / std::sqrt(norm2)
                                                              : inverse_norm_carefully(problem, i);
  }
  Eigen::Map<Eigen::MatrixXd>(normals_.data(), m, n_).noalias() = inv_norm.asDiagonal() * A;
  for (int i = 0; i < m; ++i) {
    const double lb = problem.lbA[i];
    const double ub = problem.ubA[i];
    const double inv = inv_norm[i];
    is_equality_[i] = (lb == ub) ? 1 : 0;
    if (inv == 0.0) {
      // A (numerically) zero row is the constant 0: it either always holds or never does.
      if (lb > feasibility_tol_ || ub < -feasibility_tol_) {
        return failure(QpStatus::kInfeasible, "a zero row of A has bounds that exclude 0", i);
      }
      lower_[i] = -kInf;
      upper_[i] = kInf;
      set_state(i, kIgnored);
      continue;
    }
    lower_[i] = lb * inv;
    upper_[i] = ub * inv;
    set_state(i, (lb == -kInf && ub == kInf) ? kIgnored : kFree);
  }
  return {};
}

double GoldfarbIdnani::inverse_norm_carefully(const QpProblem& problem, int i) const {
  // Scales by the largest entry first so that neither tiny nor huge rows under- or overflow.
  double amax = 0.0;
  for (int j = 0; j < n_; ++j) {
    const double a = std::fabs(problem.A(i, j));
    amax = a > amax ? a : amax;
  }
  if (amax == 0.0) return 0.0;
  double s = 0.0;
  for (int j = 0; j < n_; ++j) {
    const double a = problem.A(i, j) / amax;
    s += a * a;
  }
  const double inv = 1.0 / (amax * std::sqrt(s));
  return std::isfinite(inv) ? inv : 0.0;  // norms below ~1e-308 count as a zero row
}

double GoldfarbIdnani::value_at(int c, const double* x) const {
  if (c >= m_) return x[c - m_];
  const double* a = normals_.data() + c;
  double v = 0.0;
  for (int j = 0; j < n_; ++j) v += a[static_cast<Eigen::Index>(j) * m_] * x[j];
  return v;
}

void GoldfarbIdnani::compute_row_values() {
  if (m_ == 0) return;
  Eigen::Map<Eigen::VectorXd>(values_.data(), m_).noalias() =
      Eigen::Map<const Eigen::MatrixXd>(normals_.data(), m_, n_) * x_.head(n_);
}

double GoldfarbIdnani::slack(int c, int sign) const {
  const double v = value(c);
  return sign > 0 ? v - lower_[c] : upper_[c] - v;
}

void GoldfarbIdnani::project_constraint(int c, int sign) {
  if (c < m_) {
    const double* a = normals_.data() + c;
    for (int j = 0; j < n_; ++j) normal_[j] = a[static_cast<Eigen::Index>(j) * m_];
    factor_.project(normal_.data(), d_.data());
    if (sign < 0) {
      for (int k = 0; k < n_; ++k) d_[k] = -d_[k];
    }
  } else {
    factor_.project_unit(c - m_, static_cast<double>(sign), d_.data());
  }
}

void GoldfarbIdnani::drop_active(int k) {
  const int q = factor_.num_active();
  set_state(active_[k], kFree);
  for (int j = k; j < q - 1; ++j) {
    active_[j] = active_[j + 1];
    u_[j] = u_[j + 1];
  }
  factor_.remove(k);
}

GoldfarbIdnani::StepOutcome GoldfarbIdnani::add_constraint(int c, int sign, bool equality) {
  double u_new = 0.0;  // multiplier of c, grown by the partial steps
  for (;;) {
    const int q = factor_.num_active();
    project_constraint(c, sign);
    factor_.dual_direction(d_.data(), r_.data());
    const double outside2 = factor_.inactive_part_norm2(d_.data());
    const double total2 = outside2 + dot(d_.data(), d_.data(), q);
    const bool dependent = q == n_ || outside2 <= dependence_tol2_ * total2;

    // Largest dual step that keeps every active inequality multiplier >= 0.
    int blocking = -1;
    double t_dual = kInf;
    for (int j = 0; j < q; ++j) {
      if (is_equality_[active_[j]] || !(r_[j] > dual_tol_)) continue;
      const double ratio = u_[j] / r_[j];
      if (ratio < t_dual) {
        t_dual = ratio;
        blocking = j;
      }
    }
    const double s = slack(c, sign);

    if (dependent) {
      if (equality && std::fabs(s) <= feasibility_tol_) {
        set_state(c, kIgnored);  // implied by the active equalities
        return {};
      }
      if (blocking < 0) {
        // n is a combination of active normals with no droppable inequality: the dual is
        // unbounded along this direction, i.e. no x satisfies c with the active set.
        return {false, failure(QpStatus::kInfeasible,
                               "constraint cannot hold together with the active constraints", c)};
      }
      if (!iteration_budget_left()) {
        return {false, failure(QpStatus::kIterationLimit, "max_iterations reached", c)};
      }
      for (int j = 0; j < q; ++j) u_[j] -= t_dual * r_[j];
      u_new += t_dual;
      drop_active(blocking);
      ++iterations_;
      continue;
    }

    if (!iteration_budget_left()) {
      return {false, failure(QpStatus::kIterationLimit, "max_iterations reached", c)};
    }
    const double zn = factor_.primal_direction(d_.data(), z_.data());
    const double t_primal = s < 0.0 ? -s / zn : 0.0;
    const double t = t_primal < t_dual ? t_primal : t_dual;
    for (int i = 0; i < n_; ++i) x_[i] += t * z_[i];
    for (int j = 0; j < q; ++j) u_[j] -= t * r_[j];
    u_new += t;
    ++iterations_;
    if (t_primal <= t_dual) {
      factor_.append(d_.data());
      active_[q] = c;
      u_[q] = u_new;
      set_state(c, static_cast<std::int8_t>(sign));
      return {};
    }
    drop_active(blocking);
  }
}

GoldfarbIdnani::StepOutcome GoldfarbIdnani::add_equalities() {
  for (int c = 0; c < m_ + n_; ++c) {
    if (!is_equality_[c] || state_[c] != kFree) continue;
    const int sign = value(c) - lower_[c] <= 0.0 ? 1 : -1;  // the violated (or touching) side
    const StepOutcome step = add_constraint(c, sign, true);
    if (!step.ok) return step;
  }
  return {};
}

bool GoldfarbIdnani::append_without_step(int c, int sign) {
  const int q = factor_.num_active();
  if (q == n_) return false;
  project_constraint(c, sign);
  const double outside2 = factor_.inactive_part_norm2(d_.data());
  const double total2 = outside2 + dot(d_.data(), d_.data(), q);
  if (outside2 <= dependence_tol2_ * total2) return false;
  factor_.append(d_.data());
  active_[q] = c;
  u_[q] = 0.0;
  set_state(c, static_cast<std::int8_t>(sign));
  return true;
}

void GoldfarbIdnani::move_to_active_manifold() {
  // With N'H^-1 N = R'R: w = R^-T (b - N'x0), u = R^-1 w, x = x0 + J[:, :q] w.
  const int q = factor_.num_active();
  for (int k = 0; k < q; ++k) {
    const int c = active_[k];
    const int sign = state_[c];
    const double v0 = value_at(c, x_unconstrained_.data());
    d_[k] = sign > 0 ? lower_[c] - v0 : v0 - upper_[c];
  }
  factor_.solve_r_transposed(d_.data(), r_.data());
  factor_.dual_direction(r_.data(), u_.data());
  factor_.active_combination(r_.data(), z_.data());
  for (int i = 0; i < n_; ++i) x_[i] = x_unconstrained_[i] + z_[i];
}

int GoldfarbIdnani::most_negative_multiplier() const {
  int most_negative = -1;
  double least = 0.0;
  for (int k = 0; k < factor_.num_active(); ++k) {
    if (is_equality_[active_[k]]) continue;
    if (u_[k] < least) {
      least = u_[k];
      most_negative = k;
    }
  }
  return most_negative;
}

GoldfarbIdnani::StepOutcome GoldfarbIdnani::add_warm_start_set() {
  bool changed = false;
  for (int k = 0; k < warm_count_; ++k) {
    const int c = warm_active_[k];
    const int sign = warm_sign_[k];
    if (state_[c] != kFree || is_equality_[c]) continue;
    if (!std::isfinite(sign > 0 ? lower_[c] : upper_[c])) continue;  // that side was removed
    if (!iteration_budget_left()) break;
    if (append_without_step(c, sign)) {
      ++iterations_;
      changed = true;
    }
  }
  if (!changed) return {};
  move_to_active_manifold();
  for (int k = most_negative_multiplier(); k >= 0; k = most_negative_multiplier()) {
    if (!iteration_budget_left()) {
      return {false, failure(QpStatus::kIterationLimit, "max_iterations reached", active_[k])};
    }
    drop_active(k);
    ++iterations_;
    move_to_active_manifold();
  }
  return {};
}

int GoldfarbIdnani::most_violated_constraint() {
  // Slack of the nearer side of every constraint in one vectorised pass (+inf where not free),
  // then a plain argmin.
  const int total = m_ + n_;
  compute_row_values();
  values_.segment(m_, n_) = x_.head(n_);
  auto v = values_.head(total).array();
  slack_.head(total).array() =
      (v - lower_.head(total).array()).min(upper_.head(total).array() - v) + blocked_.head(total).array();
  const double* slack = slack_.data();
  int worst = -1;
  double worst_slack = -feasibility_tol_;
  for (int c = 0; c < total; ++c) {
    if (slack[c] < worst_slack) {
      worst_slack = slack[c];
      worst = c;
    }
  }
  return worst;
}

GoldfarbIdnani::StepOutcome GoldfarbIdnani::add_most_violated_until_feasible() {
  for (int c = most_violated_constraint(); c >= 0; c = most_violated_constraint()) {
    const double v = value(c);
    const int sign = v - lower_[c] < upper_[c] - v ? 1 : -1;
    const StepOutcome step = add_constraint(c, sign, false);
    if (!step.ok) return step;
  }
  return {};
}

void GoldfarbIdnani::remember_active_set() {
  const int q = factor_.num_active();
  for (int k = 0; k < q; ++k) {
    warm_active_[k] = active_[k];
    warm_sign_[k] = state_[active_[k]];
  }
  warm_count_ = q;
  warm_n_ = n_;
  warm_m_ = m_;
}

GiOutcome GoldfarbIdnani::solve(const QpProblem& problem, const QpSettings& settings, bool warm) {
  feasibility_tol_ = settings.feasibility_tol;
  dual_tol_ = settings.dual_tol;
  dependence_tol2_ = settings.linear_dependence_tol * settings.linear_dependence_tol;
  max_iterations_ = settings.max_iterations;

  const GiOutcome loaded = load(problem);
  if (loaded.status != QpStatus::kOptimal) return loaded;

  StepOutcome step = add_equalities();
  if (step.ok && warm && warm_count_ >= 0 && warm_n_ == n_ && warm_m_ == m_) {
    step = add_warm_start_set();
  }
  if (step.ok) step = add_most_violated_until_feasible();
  if (!step.ok) return step.failure;

  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(x_[i])) {
      // Conservative: a breakdown is reported as "no safe solution", never as optimal.
      return failure(QpStatus::kInfeasible, "numerical breakdown (non-finite iterate)", i);
    }
  }
  remember_active_set();
  return {};
}

void GoldfarbIdnani::write_result(QpResult& result) const {
  for (int i = 0; i < n_; ++i) result.x[i] = x_[i];
  result.y_rows.setZero();
  result.y_box.setZero();
  result.active_side.setZero();
  result.active_set.setConstant(-1);
  const int q = factor_.num_active();
  for (int k = 0; k < q; ++k) {
    const int c = active_[k];
    const int sign = state_[c];
    const double scale = c < m_ ? inv_norm_[c] : 1.0;
    // Stationarity in GI form is Hx + g - sum u n = 0 with n = sign * a / ||a||.
    const double y = -sign * u_[k] * scale;
    ActiveSide side = sign > 0 ? ActiveSide::kLower : ActiveSide::kUpper;
    if (is_equality_[c] && y != 0.0) side = y > 0.0 ? ActiveSide::kUpper : ActiveSide::kLower;
    if (c < m_) {
      result.y_rows[c] = y;
    } else {
      result.y_box[c - m_] = y;
    }
    result.active_side[c] = static_cast<std::int8_t>(side);
    result.active_set[k] = c;
  }
  result.num_active = q;
  result.iterations = iterations_;
}

}  // namespace semsafe::qp::detail
