// Proof that DenseQpSolver::solve allocates nothing after reserve(): this executable compiles its
// own copy of the solver with EIGEN_RUNTIME_NO_MALLOC (Eigen allocations abort while forbidden)
// and replaces operator new to count every C++ allocation (std::vector, std::string, ...).
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "filter/qp/dense_qp.h"
#include "filter/qp/qp_problem_catalogue.h"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

#include "support/counting_new.h"

using semsafe::test::g_allocations;
using semsafe::test::g_counting;

namespace semsafe::qp {
namespace {

// Forbids Eigen and C++ heap allocation for its lifetime, and reports C++ ones it saw.
class NoAllocationScope {
 public:
  NoAllocationScope() {
    g_allocations = 0;
    g_counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoAllocationScope() { stop(); }
  long stop() {
    Eigen::internal::set_is_malloc_allowed(true);
    g_counting = false;
    return g_allocations.load();
  }
};

TEST(DenseQpNoAllocationDeathTest, EigenGuardAbortsOnAForbiddenAllocation) {
  // Shows the guard is live in this build: without it the solve test below could not fail.
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::VectorXd v(1000);
        v.setZero();
      },
      "");
}

TEST(DenseQpNoAllocation, CountingNewSeesAVectorGrowth) {
  std::vector<int> v;
  NoAllocationScope scope;
  v.push_back(1);
  EXPECT_GE(scope.stop(), 1);
}

std::vector<testing::CatalogueProblem> problems_within(int n_max, int m_max) {
  std::vector<testing::CatalogueProblem> out;
  for (int k = 0; k < 60; ++k) {
    testing::RandomProblemSpec spec;
    spec.n = 1 + k % n_max;
    spec.m = (k * 37) % (m_max + 1);
    spec.pull = 1.0 + k % 6;
    spec.equality_fraction = spec.m < 10 ? 0.2 : 0.0;
    out.push_back(testing::random_feasible_problem(300 + static_cast<std::uint64_t>(k), spec));
  }
  for (auto& c : testing::hand_made_feasible_problems()) out.push_back(c);
  for (auto& c : testing::infeasible_problems()) out.push_back(c);
  for (auto& c : testing::invalid_problems()) out.push_back(c);
  return out;
}

TEST(DenseQpNoAllocation, SolveAfterReserveAllocatesNothing) {
  const int n_max = 7;
  const int m_max = 200;
  const auto problems = problems_within(n_max, m_max);
  for (bool warm : {false, true}) {
    QpSettings settings;
    settings.warm_start = warm;
    DenseQpSolver solver(settings);
    solver.reserve(n_max, m_max);
    int solved = 0;
    for (const auto& c : problems) {
      QpResult result;
      result.resize(c.problem.num_vars(), c.problem.num_rows());
      long new_calls = 0;
      {
        NoAllocationScope scope;
        solver.solve(c.problem, result);
        solver.solve(c.problem, result);  // the second one warm-starts when enabled
        new_calls = scope.stop();
      }
      EXPECT_EQ(new_calls, 0) << c.name;
      EXPECT_EQ(result.status, c.expected_status) << c.name << " " << result.detail;
      ++solved;
    }
    EXPECT_EQ(solved, static_cast<int>(problems.size()));
  }
}

}  // namespace
}  // namespace semsafe::qp
