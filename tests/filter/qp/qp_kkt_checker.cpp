#include "filter/qp/qp_kkt_checker.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace semsafe::qp::testing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double lower_of(const QpProblem& p, int c) {
  const int m = p.num_rows();
  if (c < m) return p.lbA[c];
  return p.lb.size() > 0 ? p.lb[c - m] : -kInf;
}

double upper_of(const QpProblem& p, int c) {
  const int m = p.num_rows();
  if (c < m) return p.ubA[c];
  return p.ub.size() > 0 ? p.ub[c - m] : kInf;
}

double value_of(const QpProblem& p, int c, const Eigen::VectorXd& x) {
  const int m = p.num_rows();
  return c < m ? p.A.row(c).dot(x) : x[c - m];
}

double norm_of(const QpProblem& p, int c) {
  const int m = p.num_rows();
  return c < m ? p.A.row(c).norm() : 1.0;
}

double multiplier_of(const QpResult& r, int m, int c) { return c < m ? r.y_rows[c] : r.y_box[c - m]; }

// A constraint side: constraint index and which bound (+1 upper, -1 lower).
struct Side {
  int c;
  int which;
};

}  // namespace

double objective(const QpProblem& problem, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(problem.H * x) + problem.g.dot(x);
}

double KktResiduals::worst() const {
  return std::max({stationarity, primal, dual, complementarity});
}

std::string KktResiduals::describe() const {
  std::ostringstream s;
  s << "stationarity " << stationarity << ", primal " << primal << ", dual " << dual
    << ", complementarity " << complementarity;
  if (!active_set_mismatch.empty()) s << ", active set: " << active_set_mismatch;
  return s.str();
}

KktResiduals kkt_residuals(const QpProblem& p, const QpResult& r) {
  const int n = p.num_vars();
  const int m = p.num_rows();
  KktResiduals k;

  Eigen::VectorXd residual = p.H * r.x + p.g + r.y_box;
  if (m > 0) residual += p.A.transpose() * r.y_rows;
  double scale = std::max(1.0, p.g.cwiseAbs().maxCoeff());
  scale = std::max(scale, (p.H * r.x).cwiseAbs().maxCoeff());
  scale = std::max(scale, r.y_box.cwiseAbs().maxCoeff());
  if (m > 0) scale = std::max(scale, (p.A.cwiseAbs().transpose() * r.y_rows.cwiseAbs()).maxCoeff());
  k.stationarity = residual.cwiseAbs().maxCoeff() / scale;

  for (int c = 0; c < m + n; ++c) {
    const double v = value_of(p, c, r.x);
    const double norm = norm_of(p, c);
    if (norm == 0.0) continue;
    const double lo = lower_of(p, c);
    const double hi = upper_of(p, c);
    k.primal = std::max({k.primal, (lo - v) / norm, (v - hi) / norm});

    const double y = multiplier_of(r, m, c);
    const auto side = static_cast<ActiveSide>(r.active_side[c]);
    double wrong = 0.0;
    if (side == ActiveSide::kInactive) wrong = std::fabs(y);
    if (side == ActiveSide::kLower) wrong = std::max(0.0, y);
    if (side == ActiveSide::kUpper) wrong = std::max(0.0, -y);
    k.dual = std::max(k.dual, wrong * norm / scale);

    if (side == ActiveSide::kLower) k.complementarity = std::max(k.complementarity, std::fabs(v - lo) / norm);
    if (side == ActiveSide::kUpper) k.complementarity = std::max(k.complementarity, std::fabs(v - hi) / norm);
  }

  std::vector<int> listed(static_cast<std::size_t>(m + n), 0);
  for (int i = 0; i < r.num_active; ++i) {
    const int c = r.active_set[i];
    if (c < 0 || c >= m + n) {
      k.active_set_mismatch = "index out of range";
      return k;
    }
    listed[static_cast<std::size_t>(c)] += 1;
  }
  for (int c = 0; c < m + n; ++c) {
    const bool marked = r.active_side[c] != 0;
    if (listed[static_cast<std::size_t>(c)] != (marked ? 1 : 0)) {
      k.active_set_mismatch = "constraint " + std::to_string(c) + " listed " +
                              std::to_string(listed[static_cast<std::size_t>(c)]) +
                              " times but side " + std::to_string(r.active_side[c]);
      break;
    }
  }
  return k;
}

namespace {

// Solves min 1/2 x'Hx + g'x subject to the chosen sides held with equality; false when the
// chosen normals are linearly dependent (then a smaller set reaches the same point).
bool solve_working_set(const QpProblem& p, const std::vector<Side>& sides, Eigen::VectorXd& x) {
  const int n = p.num_vars();
  const int k = static_cast<int>(sides.size());
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + k, n + k);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + k);
  kkt.topLeftCorner(n, n) = p.H;
  rhs.head(n) = -p.g;
  const int m = p.num_rows();
  for (int i = 0; i < k; ++i) {
    const int c = sides[static_cast<std::size_t>(i)].c;
    Eigen::VectorXd a = Eigen::VectorXd::Zero(n);
    if (c < m) {
      a = p.A.row(c).transpose() / p.A.row(c).norm();
    } else {
      a[c - m] = 1.0;
    }
    const double bound = sides[static_cast<std::size_t>(i)].which > 0 ? upper_of(p, c) : lower_of(p, c);
    kkt.block(0, n + i, n, 1) = a;
    kkt.block(n + i, 0, 1, n) = a.transpose();
    rhs[n + i] = bound / norm_of(p, c);
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
  lu.setThreshold(1e-10);
  if (lu.rank() < n + k) return false;
  x = lu.solve(rhs).head(n);
  return true;
}

bool is_feasible(const QpProblem& p, const Eigen::VectorXd& x, double tol) {
  for (int c = 0; c < p.num_rows() + p.num_vars(); ++c) {
    const double norm = norm_of(p, c);
    if (norm == 0.0) {
      if (lower_of(p, c) > tol || upper_of(p, c) < -tol) return false;
      continue;
    }
    const double v = value_of(p, c, x);
    if ((lower_of(p, c) - v) / norm > tol || (v - upper_of(p, c)) / norm > tol) return false;
  }
  return true;
}

struct Enumeration {
  const QpProblem& p;
  std::vector<Side> candidates;
  double tol;
  std::vector<Side> chosen;
  std::optional<double> best;

  void visit(std::size_t next) {
    Eigen::VectorXd x;
    if (solve_working_set(p, chosen, x) && is_feasible(p, x, tol)) {
      const double f = objective(p, x);
      if (!best || f < *best) best = f;
    }
    if (static_cast<int>(chosen.size()) == p.num_vars()) return;
    for (std::size_t i = next; i < candidates.size(); ++i) {
      // Both sides of one constraint never belong to one working set (unless equal: one suffices).
      bool same_constraint = false;
      for (const Side& s : chosen) same_constraint = same_constraint || s.c == candidates[i].c;
      if (same_constraint) continue;
      chosen.push_back(candidates[i]);
      visit(i + 1);
      chosen.pop_back();
    }
  }
};

}  // namespace

std::optional<double> brute_force_optimal_objective(const QpProblem& p, double feasibility_tol) {
  Enumeration e{p, {}, feasibility_tol, {}, std::nullopt};
  for (int c = 0; c < p.num_rows() + p.num_vars(); ++c) {
    if (norm_of(p, c) == 0.0) continue;
    const double lo = lower_of(p, c);
    const double hi = upper_of(p, c);
    if (std::isfinite(lo)) e.candidates.push_back({c, -1});
    if (std::isfinite(hi) && hi != lo) e.candidates.push_back({c, +1});
  }
  e.visit(0);
  return e.best;
}

}  // namespace semsafe::qp::testing
