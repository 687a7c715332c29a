// Warm start: reusing the previous active set must change only the work done, never the answer.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "filter/qp/dense_qp.h"
#include "filter/qp/qp_kkt_checker.h"
#include "filter/qp/qp_problem_catalogue.h"

namespace semsafe::qp {
namespace {

QpSettings with_warm_start(bool on) {
  QpSettings s;
  s.warm_start = on;
  return s;
}

// The next control tick: g and the finite row bounds move by about `size`.
QpProblem perturbed(const QpProblem& p, std::uint64_t seed, double size) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, size);
  QpProblem q = p;
  for (int i = 0; i < q.g.size(); ++i) q.g[i] += normal(rng);
  for (int i = 0; i < q.num_rows(); ++i) {
    const double shift = normal(rng);
    if (std::isfinite(q.lbA[i])) q.lbA[i] += shift;
    if (std::isfinite(q.ubA[i])) q.ubA[i] += shift;
  }
  return q;
}

testing::CatalogueProblem filter_like(std::uint64_t seed, int m) {
  testing::RandomProblemSpec spec;
  spec.n = 7;
  spec.m = m;
  spec.one_sided_fraction = 0.9;
  spec.pull = 5.0;
  return testing::random_feasible_problem(seed, spec);
}

TEST(DenseQpWarmStart, PerturbedProblemGivesTheColdSolutionInNoMoreIterations) {
  int warm_total = 0;
  int cold_total = 0;
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const auto base = filter_like(seed, 20 + static_cast<int>(seed % 3) * 20);
    DenseQpSolver warm(with_warm_start(true));
    ASSERT_EQ(warm.solve(base.problem).status, QpStatus::kOptimal);
    const QpProblem next = perturbed(base.problem, seed + 7000, 1e-3);
    const QpResult w = warm.solve(next);
    const QpResult c = DenseQpSolver(with_warm_start(false)).solve(next);
    // Moving bounds can close a thin feasible set; then both must say so.
    ASSERT_EQ(w.status, c.status) << "seed " << seed;
    if (c.status != QpStatus::kOptimal) continue;
    ++compared;
    EXPECT_LE((w.x - c.x).cwiseAbs().maxCoeff(), 1e-9) << "seed " << seed;
    EXPECT_LE(testing::kkt_residuals(next, w).worst(), 1e-9) << "seed " << seed;
    EXPECT_LE(w.iterations, c.iterations) << "seed " << seed;
    warm_total += w.iterations;
    cold_total += c.iterations;
  }
  EXPECT_GT(compared, 150);
  // Over many problems the warm start must actually save work.
  EXPECT_LT(warm_total, cold_total);
}

TEST(DenseQpWarmStart, LargePerturbationStillGivesTheColdSolution) {
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const auto base = filter_like(seed, 40);
    DenseQpSolver warm(with_warm_start(true));
    warm.solve(base.problem);
    const QpProblem next = perturbed(base.problem, seed + 9000, 0.5);
    const QpResult w = warm.solve(next);
    const QpResult c = DenseQpSolver(with_warm_start(false)).solve(next);
    ASSERT_EQ(w.status, c.status) << "seed " << seed;
    if (c.status != QpStatus::kOptimal) continue;
    EXPECT_LE((w.x - c.x).cwiseAbs().maxCoeff(), 1e-9) << "seed " << seed;
    EXPECT_LE(testing::kkt_residuals(next, w).worst(), 1e-9) << "seed " << seed;
  }
}

TEST(DenseQpWarmStart, ProblemsWithEqualityRowsGiveTheColdSolution) {
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    testing::RandomProblemSpec spec;
    spec.n = 7;
    spec.m = 15;
    spec.equality_fraction = 0.15;
    spec.pull = 4.0;
    const auto base = testing::random_feasible_problem(seed + 400, spec);
    DenseQpSolver warm(with_warm_start(true));
    warm.solve(base.problem);
    QpProblem next = base.problem;
    next.g += Eigen::VectorXd::Constant(next.g.size(), 1e-2);
    const QpResult w = warm.solve(next);
    const QpResult c = DenseQpSolver(with_warm_start(false)).solve(next);
    ASSERT_EQ(w.status, c.status) << "seed " << seed;
    if (c.status != QpStatus::kOptimal) continue;
    EXPECT_LE((w.x - c.x).cwiseAbs().maxCoeff(), 1e-9) << "seed " << seed;
    EXPECT_LE(testing::kkt_residuals(next, w).worst(), 1e-9) << "seed " << seed;
  }
}

TEST(DenseQpWarmStart, DifferentSizesFallBackToAColdSolve) {
  DenseQpSolver warm(with_warm_start(true));
  warm.solve(filter_like(3, 40).problem);
  const QpProblem other = filter_like(4, 41).problem;
  const QpResult w = warm.solve(other);
  const QpResult c = DenseQpSolver(with_warm_start(false)).solve(other);
  EXPECT_EQ(w.x, c.x);
  EXPECT_EQ(w.iterations, c.iterations);
}

TEST(DenseQpWarmStart, ResetWarmStartMakesTheNextSolveCold) {
  DenseQpSolver warm(with_warm_start(true));
  const QpProblem first = filter_like(5, 40).problem;
  warm.solve(first);
  warm.reset_warm_start();
  const QpProblem next = perturbed(first, 77, 1e-3);
  const QpResult w = warm.solve(next);
  const QpResult c = DenseQpSolver(with_warm_start(false)).solve(next);
  EXPECT_EQ(w.x, c.x);
  EXPECT_EQ(w.iterations, c.iterations);
}

TEST(DenseQpWarmStart, SequenceOfTicksStaysOptimal) {
  // Thirty consecutive ticks of a drifting problem solved by one warm solver.
  DenseQpSolver warm(with_warm_start(true));
  QpProblem p = filter_like(6, 80).problem;
  for (int tick = 0; tick < 30; ++tick) {
    p = perturbed(p, 500 + static_cast<std::uint64_t>(tick), 1e-2);
    const QpResult w = warm.solve(p);
    const QpResult c = DenseQpSolver(with_warm_start(false)).solve(p);
    ASSERT_EQ(w.status, c.status) << "tick " << tick;
    if (c.status != QpStatus::kOptimal) continue;
    EXPECT_LE((w.x - c.x).cwiseAbs().maxCoeff(), 1e-9) << "tick " << tick;
  }
}

}  // namespace
}  // namespace semsafe::qp
