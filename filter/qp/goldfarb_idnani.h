// Internal to filter/qp: the Goldfarb-Idnani (1983) dual active-set iteration on a validated problem,
// with every row normalised and each side of a row or box bound treated as a constraint n'x >= b.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <limits>

#include "filter/qp/active_set_factor.h"
#include "filter/qp/dense_qp.h"

namespace semsafe::qp::detail {

// Per-constraint state. Active values equal the sign s of the normal n = s * a/||a|| in n'x >= b:
// +1 for the lower side (a'x >= lbA), -1 for the upper side (-a'x >= -ubA).
enum ConstraintState : std::int8_t {
  kFree = 0,        // inactive, checked for violation
  kActiveLower = 1,
  kActiveUpper = -1,
  kIgnored = 2,     // no finite side, zero row, or a consistent linearly dependent equality
};

struct GiOutcome {
  QpStatus status = QpStatus::kOptimal;
  const char* detail = "";
  int detail_index = -1;
};

class GoldfarbIdnani {
 public:
  void reserve(int n_max, int m_max);

  // Solves a problem that passed validate_problem(). warm: try the remembered active set first
  // (ignored when the sizes differ from the remembered solve).
  GiOutcome solve(const QpProblem& problem, const QpSettings& settings, bool warm);

  // Writes x, multipliers, active set and iteration count of the last solve into result
  // (already sized for the problem).
  void write_result(QpResult& result) const;

  void forget_warm_start() { warm_count_ = -1; }

 private:
  struct StepOutcome {
    bool ok = true;
    GiOutcome failure;
  };

  GiOutcome load(const QpProblem& problem);
  GiOutcome load_rows(const QpProblem& problem);
  double inverse_norm_carefully(const QpProblem& problem, int i) const;  // 0 for a zero row
  void compute_row_values();  // values_[:m] = normalised A x
  void set_state(int c, std::int8_t state) {
    state_[c] = state;
    blocked_[c] = state == kFree ? 0.0 : std::numeric_limits<double>::infinity();
  }
  StepOutcome add_equalities();
  StepOutcome add_warm_start_set();
  StepOutcome add_most_violated_until_feasible();
  int most_violated_constraint();  // largest normalised violation beyond tolerance, or -1
  // The GI step loop for constraint c with sign s: partial (dual) steps that drop blocking
  // constraints, until a full step makes c active or the problem is proven infeasible.
  StepOutcome add_constraint(int c, int sign, bool equality);

  // Puts the previous solve's active constraints into the working set and moves to the
  // minimiser on their manifold, then drops inequalities with negative multipliers until the
  // pair is dual feasible: a valid GI starting point, whatever the previous set was.
  bool append_without_step(int c, int sign);
  void move_to_active_manifold();
  int most_negative_multiplier() const;  // active position of an inequality with u < 0, or -1

  double value_at(int c, const double* x) const;  // a_c' x (normalised) or x_i for box c - m
  double value(int c) const { return value_at(c, x_.data()); }
  double slack(int c, int sign) const;  // n'x - b for the given side: negative when violated
  void project_constraint(int c, int sign);  // d_ = J' n
  void drop_active(int k);
  void remember_active_set();
  bool iteration_budget_left() const { return iterations_ < max_iterations_; }

  int n_ = 0;
  int m_ = 0;
  int n_max_ = 0;
  int m_max_ = 0;
  double feasibility_tol_ = 0.0;
  double dual_tol_ = 0.0;
  double dependence_tol2_ = 0.0;
  int max_iterations_ = 0;
  int iterations_ = 0;

  ActiveSetFactor factor_;
  Eigen::VectorXd normals_;     // m x n column-major (like A), rows scaled to unit norm
  Eigen::VectorXd inv_norm_;    // m, 1 / ||a_i|| (0 for a zero row)
  Eigen::VectorXd values_;      // m + n, normalised A x and x at the last scan
  Eigen::VectorXd slack_;       // m + n, slack of the nearer side at the last scan
  Eigen::VectorXd blocked_;     // m + n, 0 for a free constraint, +inf otherwise (scan mask)
  Eigen::VectorXd normal_;      // n, one unit row gathered for projection
  Eigen::VectorXd lower_;     // m + n normalised lower bounds (-inf when absent)
  Eigen::VectorXd upper_;     // m + n normalised upper bounds (+inf when absent)
  Eigen::Matrix<std::int8_t, Eigen::Dynamic, 1> state_;  // m + n ConstraintState
  Eigen::Matrix<std::int8_t, Eigen::Dynamic, 1> is_equality_;  // m + n
  Eigen::VectorXd x_, z_, d_, r_;
  Eigen::VectorXd x_unconstrained_;
  Eigen::VectorXd u_;         // multipliers of the active constraints (n)
  Eigen::VectorXi active_;    // constraint index of each active position (n)

  // Active set of the last optimal solve, for warm starts.
  Eigen::VectorXi warm_active_;
  Eigen::Matrix<std::int8_t, Eigen::Dynamic, 1> warm_sign_;
  int warm_count_ = -1;
  int warm_n_ = -1;
  int warm_m_ = -1;
};

}  // namespace semsafe::qp::detail
