// Every hand-made catalogue problem, one test each: optimal ones meet KKT and their known solution,
// infeasible ones are reported as such with finite numbers, invalid ones are rejected with a reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "filter/qp/dense_qp.h"
#include "filter/qp/qp_kkt_checker.h"
#include "filter/qp/qp_problem_catalogue.h"

namespace semsafe::qp {
namespace {

using testing::CatalogueProblem;

std::string param_name(const ::testing::TestParamInfo<CatalogueProblem>& info) { return info.param.name; }

QpResult solve_cold(const QpProblem& p) {
  QpSettings s;
  s.warm_start = false;
  DenseQpSolver solver(s);
  return solver.solve(p);
}

std::vector<CatalogueProblem> feasible_where(bool (*keep)(const CatalogueProblem&)) {
  std::vector<CatalogueProblem> out;
  for (auto& c : testing::hand_made_feasible_problems()) {
    if (keep(c)) out.push_back(std::move(c));
  }
  return out;
}

class FeasibleCatalogue : public ::testing::TestWithParam<CatalogueProblem> {};

TEST_P(FeasibleCatalogue, IsOptimalAndMeetsKkt) {
  const CatalogueProblem& c = GetParam();
  const QpResult r = solve_cold(c.problem);
  ASSERT_EQ(r.status, QpStatus::kOptimal) << r.detail;
  const auto kkt = testing::kkt_residuals(c.problem, r);
  EXPECT_LE(kkt.worst(), 1e-9) << kkt.describe();
  EXPECT_TRUE(kkt.active_set_mismatch.empty()) << kkt.active_set_mismatch;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, FeasibleCatalogue,
                         ::testing::ValuesIn(testing::hand_made_feasible_problems()), param_name);

class KnownSolutionCatalogue : public ::testing::TestWithParam<CatalogueProblem> {};

TEST_P(KnownSolutionCatalogue, MatchesTheHandWorkedSolution) {
  const CatalogueProblem& c = GetParam();
  const QpResult r = solve_cold(c.problem);
  ASSERT_EQ(r.x.size(), c.known_x.size());
  EXPECT_LE((r.x - c.known_x).cwiseAbs().maxCoeff(), 1e-9) << r.x.transpose();
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, KnownSolutionCatalogue,
    ::testing::ValuesIn(feasible_where([](const CatalogueProblem& c) { return c.known_x.size() > 0; })),
    param_name);

class FeasiblePointCatalogue : public ::testing::TestWithParam<CatalogueProblem> {};

TEST_P(FeasiblePointCatalogue, ObjectiveIsNoWorseThanAtTheKnownFeasiblePoint) {
  const CatalogueProblem& c = GetParam();
  const QpResult r = solve_cold(c.problem);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_LE(r.objective, testing::objective(c.problem, c.feasible_point) + 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, FeasiblePointCatalogue,
    ::testing::ValuesIn(feasible_where([](const CatalogueProblem& c) { return c.feasible_point.size() > 0; })),
    param_name);

class InfeasibleCatalogue : public ::testing::TestWithParam<CatalogueProblem> {};

TEST_P(InfeasibleCatalogue, IsReportedInfeasibleWithFiniteNumbers) {
  const CatalogueProblem& c = GetParam();
  const QpResult r = solve_cold(c.problem);
  EXPECT_EQ(r.status, QpStatus::kInfeasible) << to_string(r.status) << " " << r.detail;
  EXPECT_TRUE(r.x.allFinite());
  EXPECT_TRUE(r.y_rows.allFinite());
  EXPECT_TRUE(r.y_box.allFinite());
  EXPECT_GT(std::strlen(r.detail), 0u);
  EXPECT_GE(r.detail_index, 0);
  EXPECT_LT(r.detail_index, c.problem.num_rows() + c.problem.num_vars());
}

TEST_P(InfeasibleCatalogue, IsInfeasibleWarmStartedToo) {
  const CatalogueProblem& c = GetParam();
  DenseQpSolver solver;  // warm start on; the second solve may reuse the first's (partial) set
  const QpResult first = solver.solve(c.problem);
  const QpResult second = solver.solve(c.problem);
  EXPECT_EQ(first.status, QpStatus::kInfeasible);
  EXPECT_EQ(second.status, QpStatus::kInfeasible);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, InfeasibleCatalogue,
                         ::testing::ValuesIn(testing::infeasible_problems()), param_name);

class InvalidCatalogue : public ::testing::TestWithParam<CatalogueProblem> {};

TEST_P(InvalidCatalogue, IsRejectedAsInvalidInputWithAReason) {
  const CatalogueProblem& c = GetParam();
  const QpResult r = solve_cold(c.problem);
  EXPECT_EQ(r.status, QpStatus::kInvalidInput) << to_string(r.status);
  EXPECT_GT(std::strlen(r.detail), 0u);
  EXPECT_TRUE(r.x.allFinite());
  EXPECT_EQ(r.num_active, 0);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, InvalidCatalogue,
                         ::testing::ValuesIn(testing::invalid_problems()), param_name);

}  // namespace
}  // namespace semsafe::qp
