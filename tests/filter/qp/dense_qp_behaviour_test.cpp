// Contract details of DenseQpSolver: multiplier signs, statuses, reasons for rejection, result
// sizing, iteration limit, determinism and timing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "filter/qp/dense_qp.h"
#include "filter/qp/qp_kkt_checker.h"
#include "filter/qp/qp_problem_catalogue.h"

namespace semsafe::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// min 1/2 x^2 + g x subject to lbA <= x <= ubA (one row) and lb <= x <= ub.
QpProblem scalar_problem(double g, double lbA, double ubA, double lb, double ub) {
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(1, 1);
  p.g = Eigen::VectorXd::Constant(1, g);
  p.A = Eigen::MatrixXd::Constant(1, 1, 2.0);
  p.lbA = Eigen::VectorXd::Constant(1, lbA);
  p.ubA = Eigen::VectorXd::Constant(1, ubA);
  p.lb = Eigen::VectorXd::Constant(1, lb);
  p.ub = Eigen::VectorXd::Constant(1, ub);
  return p;
}

QpSettings cold() {
  QpSettings s;
  s.warm_start = false;
  return s;
}

TEST(DenseQpMultipliers, UpperActiveRowHasPositiveMultiplier) {
  // Unconstrained optimum x = 3; the row 2x <= 2 holds x at 1: 1 - 3 + 2 y = 0, y = 1.
  const QpResult r = DenseQpSolver(cold()).solve(scalar_problem(-3.0, -kInf, 2.0, -kInf, kInf));
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 1.0, 1e-12);
  EXPECT_NEAR(r.y_rows[0], 1.0, 1e-12);
  EXPECT_EQ(r.active_side[0], static_cast<std::int8_t>(ActiveSide::kUpper));
  EXPECT_EQ(r.num_active, 1);
  EXPECT_EQ(r.active_set[0], 0);
}

TEST(DenseQpMultipliers, LowerActiveRowHasNegativeMultiplier) {
  // Unconstrained optimum x = -3; 2x >= -2 holds x at -1: -1 + 3 + 2 y = 0, y = -1.
  const QpResult r = DenseQpSolver(cold()).solve(scalar_problem(3.0, -2.0, kInf, -kInf, kInf));
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.y_rows[0], -1.0, 1e-12);
  EXPECT_EQ(r.active_side[0], static_cast<std::int8_t>(ActiveSide::kLower));
}

TEST(DenseQpMultipliers, BoxBoundsUseTheSameConventionAtIndexMPlusI) {
  // The box 0.5 is tighter than the row: x = 0.5, y_box = 3 - 0.5 = 2.5 (upper).
  const QpResult upper = DenseQpSolver(cold()).solve(scalar_problem(-3.0, -kInf, 2.0, -kInf, 0.5));
  ASSERT_EQ(upper.status, QpStatus::kOptimal);
  EXPECT_NEAR(upper.y_box[0], 2.5, 1e-12);
  EXPECT_EQ(upper.y_rows[0], 0.0);
  EXPECT_EQ(upper.active_side[1], static_cast<std::int8_t>(ActiveSide::kUpper));
  EXPECT_EQ(upper.active_set[0], 1);
  const QpResult lower = DenseQpSolver(cold()).solve(scalar_problem(3.0, -kInf, kInf, -0.5, kInf));
  EXPECT_NEAR(lower.y_box[0], -2.5, 1e-12);
  EXPECT_EQ(lower.active_side[1], static_cast<std::int8_t>(ActiveSide::kLower));
}

TEST(DenseQpMultipliers, EqualityRowSideFollowsTheSignOfItsMultiplier) {
  // 2x = 2 with the optimum pulled above (y > 0, upper) and below (y < 0, lower).
  for (double g : {-3.0, 3.0}) {
    const QpResult r = DenseQpSolver(cold()).solve(scalar_problem(g, 2.0, 2.0, -kInf, kInf));
    ASSERT_EQ(r.status, QpStatus::kOptimal);
    EXPECT_NEAR(r.x[0], 1.0, 1e-12);
    const auto expected = r.y_rows[0] > 0.0 ? ActiveSide::kUpper : ActiveSide::kLower;
    EXPECT_EQ(r.active_side[0], static_cast<std::int8_t>(expected));
    EXPECT_NEAR(r.y_rows[0], -(1.0 + g) / 2.0, 1e-12);
  }
}

TEST(DenseQpMultipliers, InactiveConstraintsHaveZeroMultipliers) {
  const QpResult r = DenseQpSolver(cold()).solve(scalar_problem(-0.1, -1.0, 1.0, -1.0, 1.0));
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_EQ(r.num_active, 0);
  EXPECT_EQ(r.y_rows[0], 0.0);
  EXPECT_EQ(r.y_box[0], 0.0);
  EXPECT_EQ(r.active_side[0], 0);
  EXPECT_EQ(r.active_side[1], 0);
}

TEST(DenseQpStatus, ToStringNamesEveryStatus) {
  EXPECT_STREQ(to_string(QpStatus::kOptimal), "optimal");
  EXPECT_STREQ(to_string(QpStatus::kInfeasible), "infeasible");
  EXPECT_STREQ(to_string(QpStatus::kIterationLimit), "iteration_limit");
  EXPECT_STREQ(to_string(QpStatus::kInvalidInput), "invalid_input");
}

TEST(DenseQpStatus, InvalidInputNamesTheFieldAndTheRow) {
  QpProblem p = scalar_problem(0.0, -1.0, 1.0, -1.0, 1.0);
  p.A.conservativeResize(3, 1);
  p.lbA.conservativeResize(3);
  p.ubA.conservativeResize(3);
  p.A << 1.0, 1.0, 1.0;
  p.lbA << 0.0, 0.0, 2.0;
  p.ubA << 1.0, 1.0, 1.0;
  const QpResult r = DenseQpSolver().solve(p);
  EXPECT_EQ(r.status, QpStatus::kInvalidInput);
  EXPECT_STREQ(r.detail, "lbA > ubA");
  EXPECT_EQ(r.detail_index, 2);
}

TEST(DenseQpStatus, NotPositiveDefiniteHIsInvalidInput) {
  QpProblem p = scalar_problem(0.0, -1.0, 1.0, -1.0, 1.0);
  p.H(0, 0) = 0.0;
  const QpResult r = DenseQpSolver().solve(p);
  EXPECT_EQ(r.status, QpStatus::kInvalidInput);
  EXPECT_STREQ(r.detail, "H is not positive definite");
}

TEST(DenseQpStatus, InfeasibleNamesTheConstraintThatCannotBeAdded) {
  // x >= 1 (row 0) and x <= 0 (box): whichever is added second cannot hold.
  const QpResult r = DenseQpSolver(cold()).solve(scalar_problem(0.0, 2.0, kInf, -kInf, 0.0));
  EXPECT_EQ(r.status, QpStatus::kInfeasible);
  EXPECT_TRUE(r.detail_index == 0 || r.detail_index == 1) << r.detail_index;
}

TEST(DenseQpStatus, IterationLimitIsReportedNotOptimal) {
  testing::RandomProblemSpec spec;
  spec.m = 40;
  spec.pull = 6.0;
  const auto c = testing::random_feasible_problem(7, spec);
  const QpResult full = DenseQpSolver(cold()).solve(c.problem);
  ASSERT_EQ(full.status, QpStatus::kOptimal);
  ASSERT_GE(full.iterations, 2);
  QpSettings s = cold();
  s.max_iterations = full.iterations - 1;
  const QpResult cut = DenseQpSolver(s).solve(c.problem);
  EXPECT_EQ(cut.status, QpStatus::kIterationLimit);
  EXPECT_LE(cut.iterations, s.max_iterations);
  EXPECT_TRUE(cut.x.allFinite());
}

TEST(DenseQpStatus, ExactIterationBudgetIsEnough) {
  testing::RandomProblemSpec spec;
  spec.m = 40;
  spec.pull = 6.0;
  const auto c = testing::random_feasible_problem(7, spec);
  const QpResult full = DenseQpSolver(cold()).solve(c.problem);
  QpSettings s = cold();
  s.max_iterations = full.iterations;
  EXPECT_EQ(DenseQpSolver(s).solve(c.problem).status, QpStatus::kOptimal);
}

TEST(DenseQpResult, ObjectiveIsHalfXHXPlusGX) {
  const auto c = testing::random_feasible_problem(3, {});
  const QpResult r = DenseQpSolver(cold()).solve(c.problem);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.objective, testing::objective(c.problem, r.x), 1e-12 * std::fmax(1.0, std::fabs(r.objective)));
}

TEST(DenseQpResult, IsResizedWhenTheProblemSizeChanges) {
  DenseQpSolver solver;
  QpResult r;
  solver.solve(scalar_problem(-3.0, -kInf, 2.0, -kInf, kInf), r);
  EXPECT_EQ(r.x.size(), 1);
  testing::RandomProblemSpec spec;
  spec.n = 4;
  spec.m = 9;
  solver.solve(testing::random_feasible_problem(5, spec).problem, r);
  EXPECT_EQ(r.x.size(), 4);
  EXPECT_EQ(r.y_rows.size(), 9);
  EXPECT_EQ(r.y_box.size(), 4);
  EXPECT_EQ(r.active_side.size(), 13);
  EXPECT_EQ(r.status, QpStatus::kOptimal);
}

TEST(DenseQpResult, SolveTimeIsMeasured) {
  const QpResult r = DenseQpSolver().solve(testing::random_feasible_problem(4, {}).problem);
  EXPECT_GT(r.solve_time_us, 0.0);
  EXPECT_LT(r.solve_time_us, 1e6);
}

TEST(DenseQpReserve, SmallerProblemsThanReservedAreSolved) {
  DenseQpSolver solver(cold());
  solver.reserve(7, 200);
  for (int n : {1, 3, 7}) {
    testing::RandomProblemSpec spec;
    spec.n = n;
    spec.m = 10 * n;
    const auto c = testing::random_feasible_problem(100 + static_cast<std::uint64_t>(n), spec);
    const QpResult r = solver.solve(c.problem);
    ASSERT_EQ(r.status, QpStatus::kOptimal);
    EXPECT_LE(testing::kkt_residuals(c.problem, r).worst(), 1e-9);
  }
}

TEST(DenseQpReserve, LargerProblemsThanReservedGrowTheWorkspace) {
  DenseQpSolver solver(cold());
  solver.reserve(2, 2);
  testing::RandomProblemSpec spec;
  spec.n = 9;
  spec.m = 60;
  const auto c = testing::random_feasible_problem(8, spec);
  const QpResult r = solver.solve(c.problem);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_LE(testing::kkt_residuals(c.problem, r).worst(), 1e-9);
}

TEST(DenseQpDeterminism, SameProblemTwiceGivesBitIdenticalSolution) {
  testing::RandomProblemSpec spec;
  spec.m = 80;
  const auto c = testing::random_feasible_problem(9, spec);
  DenseQpSolver reused(cold());
  const QpResult a = reused.solve(c.problem);
  const QpResult b = reused.solve(c.problem);
  const QpResult fresh = DenseQpSolver(cold()).solve(c.problem);
  ASSERT_EQ(a.status, QpStatus::kOptimal);
  for (int i = 0; i < a.x.size(); ++i) {
    EXPECT_EQ(a.x[i], b.x[i]) << i;
    EXPECT_EQ(a.x[i], fresh.x[i]) << i;
  }
  EXPECT_EQ(a.y_rows, b.y_rows);
  EXPECT_EQ(a.iterations, fresh.iterations);
}

}  // namespace
}  // namespace semsafe::qp
