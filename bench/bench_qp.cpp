// Solve time of the dense QP solver on problems shaped like the safety filter's: n = 7 joint
// velocities, m one-sided barrier rows and the FR3 velocity box, with the desired command pushed
// far enough into the rows that about 6-7 constraints are active at the optimum. Cold solves
// cycle through independent problems; warm solves follow slowly drifting closed sequences of
// control ticks, as the filter sees them. Time per iteration = time per solve.
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "core/fr3_spec.h"
#include "filter/qp/dense_qp.h"

namespace {

using semsafe::qp::DenseQpSolver;
using semsafe::qp::QpProblem;
using semsafe::qp::QpResult;
using semsafe::qp::QpSettings;
using semsafe::qp::QpStatus;

constexpr int kN = semsafe::fr3::kDof;
constexpr int kProblems = 256;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The desired velocity's distance past the rows, tuned so that 6-7 constraints end up active.
double pull_for(int m) { return m <= 20 ? 12.0 : (m <= 40 ? 8.0 : 6.0); }

// One filter-like tick. phase in [0, 1) moves the desired command and the barrier margins along
// a smooth closed path, so consecutive phases are consecutive ticks.
struct FilterLikeFamily {
  Eigen::MatrixXd H;
  Eigen::MatrixXd A;
  Eigen::VectorXd margin;      // b_i > 0: the zero command is safe
  Eigen::VectorXd margin_wobble;
  Eigen::VectorXd u_center, u_swing_a, u_swing_b;

  FilterLikeFamily(std::uint64_t seed, int m) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    // Tracking cost 1/2 |u - u_des|^2 plus a small coupled (rotation-like) penalty.
    Eigen::MatrixXd W(kN, 3);
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < kN; ++i) W(i, j) = 0.3 * normal(rng);
    H = Eigen::MatrixXd::Identity(kN, kN) + W * W.transpose();
    A.resize(m, kN);
    margin.resize(m);
    margin_wobble.resize(m);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < kN; ++j) A(i, j) = normal(rng);
      margin[i] = (0.05 + 0.95 * unit(rng)) * A.row(i).norm();
      margin_wobble[i] = 0.02 * margin[i];
    }
    auto random_unit = [&] {
      Eigen::VectorXd v(kN);
      for (int j = 0; j < kN; ++j) v[j] = normal(rng);
      return Eigen::VectorXd(v.normalized());
    };
    u_center = pull_for(m) * random_unit();
    u_swing_a = 0.05 * random_unit();
    u_swing_b = 0.05 * random_unit();
  }

  QpProblem tick(double phase) const {
    const double angle = 2.0 * M_PI * phase;
    QpProblem p;
    p.H = H;
    const Eigen::VectorXd u_des = u_center + std::cos(angle) * u_swing_a + std::sin(angle) * u_swing_b;
    p.g = -(H * u_des);
    p.A = A;
    p.lbA = Eigen::VectorXd::Constant(A.rows(), -kInf);
    p.ubA = margin + std::sin(angle) * margin_wobble;
    p.lb.resize(kN);
    p.ub.resize(kN);
    for (int j = 0; j < kN; ++j) {
      p.lb[j] = -semsafe::fr3::kDqMax[static_cast<std::size_t>(j)];
      p.ub[j] = semsafe::fr3::kDqMax[static_cast<std::size_t>(j)];
    }
    return p;
  }
};

std::vector<QpProblem> independent_problems(int m) {
  std::vector<QpProblem> out;
  for (int k = 0; k < kProblems; ++k) out.push_back(FilterLikeFamily(1000 + k, m).tick(0.0));
  return out;
}

struct Counts {
  double active = 0.0;       // rows and box bounds
  double active_rows = 0.0;  // barrier rows only
  double iterations = 0.0;
  double not_optimal = 0.0;
  void add(const QpResult& r, int m) {
    active += r.num_active;
    for (int i = 0; i < r.num_active; ++i) active_rows += r.active_set[i] < m ? 1.0 : 0.0;
    iterations += r.iterations;
    not_optimal += r.status == QpStatus::kOptimal ? 0.0 : 1.0;
  }
  void report(benchmark::State& state) const {
    using benchmark::Counter;
    state.counters["active"] = Counter(active, Counter::kAvgIterations);
    state.counters["active_rows"] = Counter(active_rows, Counter::kAvgIterations);
    state.counters["iterations"] = Counter(iterations, Counter::kAvgIterations);
    state.counters["not_optimal"] = Counter(not_optimal, Counter::kAvgIterations);
  }
};

QpSettings settings_with_warm_start(bool warm) {
  QpSettings s;
  s.warm_start = warm;
  return s;
}

// Each solve is an independent problem: no previous active set helps.
void BM_QpCold(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const auto problems = independent_problems(m);
  DenseQpSolver solver(settings_with_warm_start(false));
  solver.reserve(kN, m);
  QpResult result;
  result.resize(kN, m);
  Counts counts;
  std::size_t k = 0;
  for (auto _ : state) {
    solver.solve(problems[k], result);
    benchmark::DoNotOptimize(result.x.data());
    counts.add(result, m);
    k = k + 1 == problems.size() ? 0 : k + 1;
  }
  counts.report(state);
}

// kFamilies filters, each with its own warm solver, advance one tick in turn: every solve
// warm-starts from the same family's previous tick, and the active counts match the cold set's.
void BM_QpWarm(benchmark::State& state) {
  constexpr int kFamilies = 16;
  constexpr int kTicks = kProblems / kFamilies;
  const int m = static_cast<int>(state.range(0));
  std::vector<std::vector<QpProblem>> ticks(kFamilies);
  std::vector<DenseQpSolver> solvers;
  QpResult result;
  result.resize(kN, m);
  for (int f = 0; f < kFamilies; ++f) {
    const FilterLikeFamily family(1000 + f, m);
    for (int t = 0; t < kTicks; ++t) ticks[f].push_back(family.tick(static_cast<double>(t) / kTicks));
    solvers.emplace_back(settings_with_warm_start(true));
    solvers.back().reserve(kN, m);
    solvers.back().solve(ticks[f].back(), result);  // the tick before the first timed one
  }
  Counts counts;
  int f = 0;
  int t = 0;
  for (auto _ : state) {
    solvers[f].solve(ticks[f][t], result);
    benchmark::DoNotOptimize(result.x.data());
    counts.add(result, m);
    if (++f == kFamilies) {
      f = 0;
      t = t + 1 == kTicks ? 0 : t + 1;
    }
  }
  counts.report(state);
}

BENCHMARK(BM_QpCold)->Arg(20)->Arg(40)->Arg(80)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QpWarm)->Arg(20)->Arg(40)->Arg(80)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
