#include "filter/qp/qp_input_check.h"

#include <cmath>
#include <limits>

namespace semsafe::qp::detail {
namespace {

// Relative asymmetry of H tolerated as round-off of an assembled symmetric matrix.
constexpr double kSymmetryTol = 1e-10;
constexpr double kInf = std::numeric_limits<double>::infinity();

InputCheck bad(const char* detail, int index = -1) { return InputCheck{false, detail, index}; }

// True when every entry is finite: x * 0 is NaN exactly for NaN and inf and 0 otherwise, and
// Eigen's vectorised sum cannot overflow on zeros. The culprit is searched only on failure.
bool all_finite(const double* v, Eigen::Index size) {
  return (Eigen::Map<const Eigen::ArrayXd>(v, size) * 0.0).sum() == 0.0;
}

InputCheck check_sizes(const QpProblem& p) {
  const int n = p.num_vars();
  const int m = p.num_rows();
  if (n < 1) return bad("H is empty (no variables)");
  if (p.H.cols() != n) return bad("H is not square");
  if (p.g.size() != n) return bad("g size differs from the size of H");
  if (m > 0 && p.A.cols() != n) return bad("A column count differs from the size of H");
  if (p.lbA.size() != m) return bad("lbA size differs from the row count of A");
  if (p.ubA.size() != m) return bad("ubA size differs from the row count of A");
  if (p.lb.size() != 0 && p.lb.size() != n) return bad("lb must be empty or of size n");
  if (p.ub.size() != 0 && p.ub.size() != n) return bad("ub must be empty or of size n");
  return {};
}

InputCheck check_numbers(const QpProblem& p) {
  const int n = p.num_vars();
  if (!all_finite(p.H.data(), p.H.size())) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (!std::isfinite(p.H(i, j))) return bad("H has a NaN or infinite entry", i);
  }
  double h_scale = 0.0;
  for (Eigen::Index k = 0; k < p.H.size(); ++k) {
    const double h = std::fabs(p.H.data()[k]);
    h_scale = h > h_scale ? h : h_scale;
  }
  for (int j = 0; j < n; ++j) {
    for (int i = j + 1; i < n; ++i) {
      if (std::fabs(p.H(i, j) - p.H(j, i)) > kSymmetryTol * h_scale) return bad("H is not symmetric", i);
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(p.g[i])) return bad("g has a NaN or infinite entry", i);
  }
  if (!all_finite(p.A.data(), p.A.size())) {
    for (int j = 0; j < p.A.cols(); ++j)
      for (int i = 0; i < p.num_rows(); ++i)
        if (!std::isfinite(p.A(i, j))) return bad("A has a NaN or infinite entry", i);
  }
  return {};
}

// Bounds may be infinite on their own side only; index is the constraint index.
InputCheck check_bound_pair(double lo, double hi, int index, bool is_box) {
  if (std::isnan(lo)) return bad(is_box ? "lb is NaN" : "lbA is NaN", index);
  if (std::isnan(hi)) return bad(is_box ? "ub is NaN" : "ubA is NaN", index);
  if (lo == kInf) return bad(is_box ? "lb is +inf" : "lbA is +inf", index);
  if (hi == -kInf) return bad(is_box ? "ub is -inf" : "ubA is -inf", index);
  if (lo > hi) return bad(is_box ? "lb > ub" : "lbA > ubA", index);
  return {};
}

InputCheck check_bounds(const QpProblem& p) {
  const int m = p.num_rows();
  for (int i = 0; i < m; ++i) {
    const InputCheck c = check_bound_pair(p.lbA[i], p.ubA[i], i, false);
    if (!c.ok) return c;
  }
  for (int i = 0; i < p.num_vars(); ++i) {
    const double lo = p.lb.size() > 0 ? p.lb[i] : -kInf;
    const double hi = p.ub.size() > 0 ? p.ub[i] : kInf;
    const InputCheck c = check_bound_pair(lo, hi, m + i, true);
    if (!c.ok) return c;
  }
  return {};
}

}  // namespace

InputCheck check_problem(const QpProblem& problem) {
  InputCheck c = check_sizes(problem);
  if (c.ok) c = check_numbers(problem);
  if (c.ok) c = check_bounds(problem);
  return c;
}

}  // namespace semsafe::qp::detail
