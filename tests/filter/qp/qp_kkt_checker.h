// Test helpers that judge a QP result without trusting the solver: KKT residuals computed from the
// problem data alone, and a brute-force reference optimum over all working sets of small problems.
#pragma once

#include <optional>
#include <string>

#include "filter/qp/dense_qp.h"

namespace semsafe::qp::testing {

// Each residual is dimensionless, so one tolerance (e.g. 1e-9) fits problems of any scale.
struct KktResiduals {
  // ||Hx + g + A'y + y_box||_inf over the largest term that enters the sum.
  double stationarity = 0.0;
  // Largest constraint violation as a distance: row residual / ||a_i||, box residual as is.
  double primal = 0.0;
  // Largest wrong-sign or inactive multiplier, as its contribution |y_i| ||a_i|| relative to the
  // stationarity scale: y <= 0 on a lower-active, y >= 0 on an upper-active, 0 on an inactive side.
  double dual = 0.0;
  // Largest distance of an active constraint from its active bound (active must mean tight).
  double complementarity = 0.0;
  // Empty when the active set listing agrees with active_side; otherwise what disagrees.
  std::string active_set_mismatch;

  double worst() const;
  std::string describe() const;
};

KktResiduals kkt_residuals(const QpProblem& problem, const QpResult& result);

// Exhaustive reference for small problems (n <= 4, m + n <= 10): every set of at most n constraint
// sides, solved as an equality-constrained QP; the least objective over the primal-feasible ones
// is the optimum. nullopt means no candidate is feasible, i.e. the problem is infeasible.
std::optional<double> brute_force_optimal_objective(const QpProblem& problem,
                                                    double feasibility_tol = 1e-9);

double objective(const QpProblem& problem, const Eigen::VectorXd& x);

}  // namespace semsafe::qp::testing
