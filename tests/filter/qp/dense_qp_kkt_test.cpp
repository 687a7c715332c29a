// Large seeded sweeps: KKT conditions on thousands of random feasible problems, and agreement with
// a brute-force reference (objective and feasibility) on small ones.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <sstream>

#include "filter/qp/dense_qp.h"
#include "filter/qp/qp_kkt_checker.h"
#include "filter/qp/qp_problem_catalogue.h"

namespace semsafe::qp {
namespace {

using testing::brute_force_optimal_objective;
using testing::kkt_residuals;
using testing::random_feasible_problem;
using testing::random_maybe_infeasible_problem;
using testing::RandomProblemSpec;

constexpr double kKktTol = 1e-9;

QpSettings cold_settings() {
  QpSettings s;
  s.warm_start = false;
  return s;
}

// The k-th problem of the sweep: n = 7, m cycling through 0..200, varied conditioning, box
// density, pull and (for small m) a few equality rows.
RandomProblemSpec sweep_spec(int k) {
  RandomProblemSpec spec;
  spec.n = 7;
  spec.m = k % 201;
  spec.log10_condition = static_cast<double>(k % 4);
  spec.box_fraction = (k % 3) * 0.5;
  spec.one_sided_fraction = (k % 2) ? 0.8 : 0.3;
  spec.pull = 0.5 + (k % 7);
  spec.equality_fraction = (spec.m <= 20 && k % 5 == 0) ? 0.1 : 0.0;
  spec.log10_row_scale_spread = (k % 11 == 0) ? 3.0 : 0.0;
  return spec;
}

TEST(DenseQpRandomSweep, ThreeThousandFeasibleProblemsSatisfyKktTo1e9) {
  DenseQpSolver solver(cold_settings());
  solver.reserve(7, 200);
  QpResult result;
  int failures = 0;
  std::ostringstream first_failures;
  double worst = 0.0;
  int total_active = 0;
  for (int k = 0; k < 3000; ++k) {
    const auto c = random_feasible_problem(1000 + static_cast<std::uint64_t>(k), sweep_spec(k));
    solver.solve(c.problem, result);
    const auto kkt = kkt_residuals(c.problem, result);
    worst = std::fmax(worst, kkt.worst());
    total_active += result.num_active;
    const bool ok = result.status == QpStatus::kOptimal && kkt.worst() <= kKktTol &&
                    kkt.active_set_mismatch.empty();
    if (!ok && ++failures <= 5) {
      first_failures << c.name << " (m=" << c.problem.num_rows() << "): " << to_string(result.status)
                     << " " << result.detail << "; " << kkt.describe() << "\n";
    }
  }
  EXPECT_EQ(failures, 0) << first_failures.str();
  // The sweep is only meaningful if constraints are actually active at the optima.
  EXPECT_GT(total_active, 3000) << "worst residual " << worst;
}

TEST(DenseQpRandomSweep, ObjectiveMatchesBruteForceOnSmallProblems) {
  DenseQpSolver solver(cold_settings());
  int compared = 0;
  for (int k = 0; k < 300; ++k) {
    RandomProblemSpec spec;
    spec.n = 1 + k % 3;
    spec.m = k % 6;
    spec.box_fraction = 0.5;
    spec.equality_fraction = (k % 4 == 0) ? 0.2 : 0.0;
    spec.pull = 0.5 + (k % 5);
    const auto c = random_feasible_problem(50000 + static_cast<std::uint64_t>(k), spec);
    const QpResult r = solver.solve(c.problem);
    const auto reference = brute_force_optimal_objective(c.problem);
    ASSERT_TRUE(reference.has_value()) << c.name << ": the reference finds no feasible point";
    ASSERT_EQ(r.status, QpStatus::kOptimal) << c.name << ": " << r.detail;
    EXPECT_NEAR(r.objective, *reference, 1e-9 * std::fmax(1.0, std::fabs(*reference))) << c.name;
    ++compared;
  }
  EXPECT_EQ(compared, 300);
}

TEST(DenseQpRandomSweep, FeasibilityVerdictMatchesBruteForceOnRandomBounds) {
  DenseQpSolver solver(cold_settings());
  int infeasible = 0;
  int feasible = 0;
  for (int k = 0; k < 300; ++k) {
    const int n = 1 + k % 3;
    const int m = 2 + k % 5;
    const QpProblem p = random_maybe_infeasible_problem(90000 + static_cast<std::uint64_t>(k), n, m);
    const QpResult r = solver.solve(p);
    const auto reference = brute_force_optimal_objective(p);
    if (reference) {
      ++feasible;
      ASSERT_EQ(r.status, QpStatus::kOptimal) << "seed " << 90000 + k << ": " << r.detail;
      EXPECT_NEAR(r.objective, *reference, 1e-9 * std::fmax(1.0, std::fabs(*reference)));
    } else {
      ++infeasible;
      EXPECT_EQ(r.status, QpStatus::kInfeasible) << "seed " << 90000 + k;
      EXPECT_TRUE(r.x.allFinite());
    }
  }
  // Both verdicts must occur for the comparison to test anything.
  EXPECT_GT(feasible, 30);
  EXPECT_GT(infeasible, 30);
}

}  // namespace
}  // namespace semsafe::qp
