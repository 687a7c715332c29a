// Dense convex QP solver for the safety filter (Goldfarb-Idnani dual active set, on Eigen):
//   minimise 1/2 x'Hx + g'x   subject to   lbA <= A x <= ubA,   lb <= x <= ub.
// H must be symmetric positive definite. Infinite bounds (+-inf) mark one-sided or absent rows.
// Settings in, result out; "infeasible" and "iteration limit" are statuses, not exceptions.
// After DenseQpSolver::reserve(n, m) (and QpResult::resize) the solve performs no heap allocation
// (tested with EIGEN_RUNTIME_NO_MALLOC and a counting operator new).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <memory>

namespace semsafe::qp {

struct QpProblem {
  Eigen::MatrixXd H;     // n x n, symmetric positive definite
  Eigen::VectorXd g;     // n
  Eigen::MatrixXd A;     // m x n (m may be 0)
  Eigen::VectorXd lbA;   // m, may hold -inf
  Eigen::VectorXd ubA;   // m, may hold +inf
  Eigen::VectorXd lb;    // n, may hold -inf (or be empty: no box)
  Eigen::VectorXd ub;    // n, may hold +inf (or be empty: no box)

  int num_vars() const { return static_cast<int>(H.rows()); }
  int num_rows() const { return static_cast<int>(A.rows()); }
};

struct QpSettings {
  int max_iterations = 200;           // active-set changes (adds + drops) before kIterationLimit
  // A constraint counts as violated beyond this distance (x units): each row is normalised,
  // so the test is (lbA_i - a_i'x) / ||a_i|| > feasibility_tol, and likewise for the box.
  double feasibility_tol = 1e-10;
  double dual_tol = 1e-12;            // a dual-direction entry r_j counts as positive beyond this
  // A new normal is linearly dependent on the active ones when the part of L^-1 n outside their
  // span is below this fraction of ||L^-1 n|| (then only a dual step, or an infeasibility proof).
  double linear_dependence_tol = 1e-10;
  bool warm_start = true;             // try the previous solve's active set first
};

enum class QpStatus : std::uint8_t {
  kOptimal,          // KKT conditions hold
  kInfeasible,       // no x satisfies the constraints (certified by the dual step)
  kIterationLimit,   // stopped at max_iterations; solution is the last dual iterate
  kInvalidInput,     // NaN/inf in H, g or A, NaN bounds, lb > ub, lbA = +inf, ubA = -inf,
                     // wrong sizes, H not symmetric or not (numerically) positive definite
};
const char* to_string(QpStatus s);

// Which side of a constraint is active. General rows are indices 0..m-1, box bounds m..m+n-1.
enum class ActiveSide : std::int8_t { kInactive = 0, kLower = -1, kUpper = 1 };

struct QpResult {
  QpStatus status = QpStatus::kInvalidInput;
  Eigen::VectorXd x;            // n, the solution (valid when kOptimal)
  Eigen::VectorXd y_rows;       // m, multipliers of the general rows: >0 upper active, <0 lower active
  Eigen::VectorXd y_box;        // n, multipliers of the box bounds, same sign convention
  // Stationarity: H x + g + A' y_rows + y_box = 0.
  int num_active = 0;
  Eigen::VectorXi active_set;   // first num_active entries: constraint indices (rows, then m + i for box i)
  Eigen::Matrix<std::int8_t, Eigen::Dynamic, 1> active_side;  // m + n, ActiveSide of each constraint
  int iterations = 0;
  double objective = 0.0;
  double solve_time_us = 0.0;
  // When status != kOptimal: a static one-line reason (never allocated) and where it applies:
  // the constraint index (row i, or m + i for box i) or the H/g entry row; -1 when none.
  const char* detail = "";
  int detail_index = -1;

  // Sizes x, y_rows, y_box, active_set (n) and active_side (m + n); solve() on a problem of
  // exactly these sizes then allocates nothing for the result.
  void resize(int n, int m);
};

class DenseQpSolver {
 public:
  explicit DenseQpSolver(QpSettings settings = {});

  // Pre-allocates the workspace for up to n variables and m general rows. solve() on a problem
  // within these sizes allocates nothing.
  void reserve(int n, int m);

  // Solves the problem. The result's vectors are resized to the problem's sizes when they differ
  // (an allocation; QpResult::resize or a previous solve of the same sizes avoids it). Warm start
  // uses the active set of the previous optimal solve when the problem sizes match.
  void solve(const QpProblem& problem, QpResult& result);
  QpResult solve(const QpProblem& problem);

  // Forget the previous active set (e.g. when the scene changes).
  void reset_warm_start();

  const QpSettings& settings() const { return settings_; }

 private:
  struct Workspace;
  QpSettings settings_;
  // pimpl keeps Eigen workspace details out of the header.
  struct WorkspaceDeleter { void operator()(Workspace*) const; };
  std::unique_ptr<Workspace, WorkspaceDeleter> ws_;
};

}  // namespace semsafe::qp
