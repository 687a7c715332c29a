// The shared catalogue of QP test problems (Drake style): seeded random feasible problems and
// hand-made edge cases, each with the status (and, where known by hand, the solution) expected.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "filter/qp/dense_qp.h"

namespace semsafe::qp::testing {

struct CatalogueProblem {
  std::string name;  // letters, digits and '_' only, so it can name a parameterised test
  QpProblem problem;
  QpStatus expected_status = QpStatus::kOptimal;
  Eigen::VectorXd known_x;         // the solution worked out by hand; empty when not known
  Eigen::VectorXd feasible_point;  // a point satisfying every constraint; empty when not known
};

struct RandomProblemSpec {
  int n = 7;
  int m = 20;
  double equality_fraction = 0.0;    // rows with lbA == ubA
  double one_sided_fraction = 0.5;   // of the other rows: only one finite side
  double box_fraction = 0.5;         // variables with a finite box (two-sided)
  double log10_condition = 2.0;      // of H (eigenvalues from 1 to 10^this)
  double log10_row_scale_spread = 0.0;  // row norms spread over 10^[-s, s]
  double pull = 3.0;  // distance of the unconstrained optimum from the feasible point, so that
                      // rows become active at the optimum
};

// Random SPD H, random A, and bounds built around a random feasible point (so feasibility is
// known); the unconstrained optimum is pulled away from that point so that rows become active.
CatalogueProblem random_feasible_problem(std::uint64_t seed, const RandomProblemSpec& spec);

// A random problem of the given sizes whose bounds are drawn without a known feasible point:
// some are feasible, some are not (used against a brute-force reference).
QpProblem random_maybe_infeasible_problem(std::uint64_t seed, int n, int m);

// Hand-made problems with an optimum: unconstrained, only box, equality rows, degenerate vertex,
// duplicate rows, nearly parallel rows, huge and tiny row norms, box-stopped directions, m = 0, n = 1.
std::vector<CatalogueProblem> hand_made_feasible_problems();

// Problems with no feasible point: contradictory pairs, box vs row, three pairwise-feasible rows,
// inconsistent equalities, and seeded random problems with one contradicting row appended.
std::vector<CatalogueProblem> infeasible_problems();

// Problems the solver must reject as kInvalidInput (NaN/inf data, crossed bounds, wrong sizes,
// H not symmetric or not positive definite).
std::vector<CatalogueProblem> invalid_problems();

// Every catalogue problem above.
std::vector<CatalogueProblem> all_catalogue_problems();

}  // namespace semsafe::qp::testing
