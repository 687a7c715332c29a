#include "filter/qp/qp_problem_catalogue.h"

#include <Eigen/QR>

#include <cmath>
#include <limits>
#include <random>

namespace semsafe::qp::testing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

Eigen::VectorXd gaussian_vector(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = normal(rng);
  return v;
}

// H = Q diag(lambda) Q' with lambda log-spread over [1, 10^log10_condition].
Eigen::MatrixXd random_spd(std::mt19937_64& rng, int n, double log10_condition) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::MatrixXd M(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) M(i, j) = normal(rng);
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ();
  Eigen::VectorXd lambda(n);
  for (int i = 0; i < n; ++i) {
    const double u = n == 1 ? 0.0 : (i == 0 ? 0.0 : (i == n - 1 ? 1.0 : unit(rng)));
    lambda[i] = std::pow(10.0, u * log10_condition);
  }
  Eigen::MatrixXd H = Q * lambda.asDiagonal() * Q.transpose();
  return 0.5 * (H + H.transpose());
}

// An empty problem of n variables and m rows: no bounds anywhere.
QpProblem blank(int n, int m) {
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(n, n);
  p.g = Eigen::VectorXd::Zero(n);
  p.A = Eigen::MatrixXd::Zero(m, n);
  p.lbA = Eigen::VectorXd::Constant(m, -kInf);
  p.ubA = Eigen::VectorXd::Constant(m, kInf);
  return p;
}

CatalogueProblem entry(std::string name, QpProblem p, QpStatus status, Eigen::VectorXd known_x = {}) {
  CatalogueProblem c;
  c.name = std::move(name);
  c.problem = std::move(p);
  c.expected_status = status;
  c.known_x = std::move(known_x);
  return c;
}

void add_row(QpProblem& p, int row, Eigen::VectorXd a, double lo, double hi) {
  p.A.row(row) = a.transpose();
  p.lbA[row] = lo;
  p.ubA[row] = hi;
}

}  // namespace

CatalogueProblem random_feasible_problem(std::uint64_t seed, const RandomProblemSpec& spec) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = spec.n;
  const int m = spec.m;
  CatalogueProblem c;
  c.name = "random_seed_" + std::to_string(seed);
  QpProblem& p = c.problem;
  p.H = random_spd(rng, n, spec.log10_condition);
  const Eigen::VectorXd x_feasible = gaussian_vector(rng, n);

  p.A.resize(m, n);
  p.lbA.resize(m);
  p.ubA.resize(m);
  for (int i = 0; i < m; ++i) {
    const double scale = std::pow(10.0, (2.0 * unit(rng) - 1.0) * spec.log10_row_scale_spread);
    const Eigen::VectorXd a = scale * gaussian_vector(rng, n);
    const double at = a.dot(x_feasible);
    // Slacks in row units; some rows pass exactly through the feasible point.
    const double slack_lo = unit(rng) < 0.1 ? 0.0 : scale * unit(rng);
    const double slack_hi = unit(rng) < 0.1 ? 0.0 : scale * unit(rng);
    const double kind = unit(rng);
    if (kind < spec.equality_fraction) {
      add_row(p, i, a, at, at);
    } else if (unit(rng) < spec.one_sided_fraction) {
      if (unit(rng) < 0.5) {
        add_row(p, i, a, -kInf, at + slack_hi);
      } else {
        add_row(p, i, a, at - slack_lo, kInf);
      }
    } else {
      add_row(p, i, a, at - slack_lo, at + slack_hi);
    }
  }
  p.lb.resize(n);
  p.ub.resize(n);
  for (int j = 0; j < n; ++j) {
    if (unit(rng) < spec.box_fraction) {
      p.lb[j] = x_feasible[j] - 0.5 * unit(rng);
      p.ub[j] = x_feasible[j] + 0.5 * unit(rng);
    } else {
      p.lb[j] = -kInf;
      p.ub[j] = kInf;
    }
  }
  Eigen::VectorXd direction = gaussian_vector(rng, n);
  direction.normalize();
  const Eigen::VectorXd x_unconstrained = x_feasible + spec.pull * direction;
  p.g = -(p.H * x_unconstrained);
  c.feasible_point = x_feasible;
  return c;
}

QpProblem random_maybe_infeasible_problem(std::uint64_t seed, int n, int m) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  QpProblem p = blank(n, m);
  p.H = random_spd(rng, n, 1.0);
  p.g = gaussian_vector(rng, n);
  for (int i = 0; i < m; ++i) {
    const Eigen::VectorXd a = gaussian_vector(rng, n);
    const double center = 2.0 * (unit(rng) - 0.5);
    const double kind = unit(rng);
    if (kind < 0.4) {
      add_row(p, i, a, -kInf, center);
    } else if (kind < 0.8) {
      add_row(p, i, a, center, kInf);
    } else {
      add_row(p, i, a, center - 0.3 * unit(rng), center + 0.3 * unit(rng));
    }
  }
  p.lb = Eigen::VectorXd::Constant(n, -kInf);
  p.ub = Eigen::VectorXd::Constant(n, kInf);
  for (int j = 0; j < n; ++j) {
    if (unit(rng) < 0.5) {
      p.lb[j] = -1.0 - unit(rng);
      p.ub[j] = 1.0 + unit(rng);
    }
  }
  return p;
}

std::vector<CatalogueProblem> hand_made_feasible_problems() {
  std::vector<CatalogueProblem> out;
  const auto ok = QpStatus::kOptimal;
  {  // min x1^2 + 2 x2^2 - 2 x1 - 4 x2, nothing else.
    QpProblem p = blank(2, 0);
    p.H.diagonal() << 2.0, 4.0;
    p.g << -2.0, -4.0;
    out.push_back(entry("unconstrained", p, ok, vec({1.0, 1.0})));
  }
  {  // Box clips two coordinates, the third is free inside.
    QpProblem p = blank(3, 0);
    p.g << -3.0, 3.0, -0.5;
    p.lb = Eigen::VectorXd::Constant(3, -1.0);
    p.ub = Eigen::VectorXd::Constant(3, 1.0);
    out.push_back(entry("only_box", p, ok, vec({1.0, -1.0, 0.5})));
  }
  {  // Nearest point to 0 on {x1 + x2 + x3 = 3, x1 - x2 = 0}.
    QpProblem p = blank(3, 2);
    add_row(p, 0, vec({1.0, 1.0, 1.0}), 3.0, 3.0);
    add_row(p, 1, vec({1.0, -1.0, 0.0}), 0.0, 0.0);
    out.push_back(entry("equality_rows", p, ok, vec({1.0, 1.0, 1.0})));
  }
  {  // Two of three equalities are the same plane: the dependent one must be tolerated.
    QpProblem p = blank(2, 3);
    add_row(p, 0, vec({1.0, 1.0}), 1.0, 1.0);
    add_row(p, 1, vec({2.0, 2.0}), 2.0, 2.0);
    add_row(p, 2, vec({1.0, -1.0}), 0.0, 0.0);
    p.g << -3.0, 1.0;
    out.push_back(entry("dependent_consistent_equalities", p, ok, vec({0.5, 0.5})));
  }
  {  // Equality with a box: x = e1 with the sum multiplier 1 and x2, x3 held at their lower bound.
    QpProblem p = blank(3, 1);
    add_row(p, 0, vec({1.0, 1.0, 1.0}), 1.0, 1.0);
    p.g << -2.0, 0.0, 0.0;
    p.lb = Eigen::VectorXd::Zero(3);
    p.ub = Eigen::VectorXd::Constant(3, kInf);
    out.push_back(entry("equality_row_with_box", p, ok, vec({1.0, 0.0, 0.0})));
  }
  {  // A box variable fixed by lb == ub.
    QpProblem p = blank(2, 0);
    p.g << -1.0, -1.0;
    p.lb = vec({0.3, -kInf});
    p.ub = vec({0.3, kInf});
    out.push_back(entry("fixed_box_variable", p, ok, vec({0.3, 1.0})));
  }
  {  // Five rows through the origin (more than n = 2) and the pull into their common corner.
    QpProblem p = blank(2, 5);
    add_row(p, 0, vec({1.0, 0.0}), -kInf, 0.0);
    add_row(p, 1, vec({0.0, 1.0}), -kInf, 0.0);
    add_row(p, 2, vec({1.0, 1.0}), -kInf, 0.0);
    add_row(p, 3, vec({1.0, 2.0}), -kInf, 0.0);
    add_row(p, 4, vec({2.0, 1.0}), -kInf, 0.0);
    p.g << -1.0, -1.0;
    out.push_back(entry("degenerate_vertex", p, ok, vec({0.0, 0.0})));
  }
  {  // Degenerate vertex in 3-D: four planes through one point, pulled into it.
    QpProblem p = blank(3, 4);
    add_row(p, 0, vec({1.0, 0.0, 0.0}), -kInf, 1.0);
    add_row(p, 1, vec({0.0, 1.0, 0.0}), -kInf, 1.0);
    add_row(p, 2, vec({0.0, 0.0, 1.0}), -kInf, 1.0);
    add_row(p, 3, vec({1.0, 1.0, 1.0}), -kInf, 3.0);
    p.g << -5.0, -5.0, -5.0;
    out.push_back(entry("degenerate_vertex_3d", p, ok, vec({1.0, 1.0, 1.0})));
  }
  {  // The same half-plane three times (one copy scaled by 3).
    QpProblem p = blank(2, 3);
    add_row(p, 0, vec({1.0, 1.0}), -kInf, 1.0);
    add_row(p, 1, vec({1.0, 1.0}), -kInf, 1.0);
    add_row(p, 2, vec({3.0, 3.0}), -kInf, 3.0);
    p.g << -2.0, -2.0;
    out.push_back(entry("duplicate_rows", p, ok, vec({0.5, 0.5})));
  }
  {  // x1 <= 0 and a row at 1e-8 rad from it; only the tilted one is active at the optimum.
    const double th = 1e-8;
    QpProblem p = blank(2, 2);
    add_row(p, 0, vec({1.0, 0.0}), -kInf, 0.0);
    add_row(p, 1, vec({std::cos(th), std::sin(th)}), -kInf, 0.0);
    p.g << -1.0, -1.0;
    const double s = std::sin(th);
    const double co = std::cos(th);
    out.push_back(entry("nearly_parallel_rows", p, ok, vec({s * s - s * co, co * co - s * co})));
  }
  {  // Same bounds written with row norms 1e8 and 1e-8.
    QpProblem p = blank(2, 2);
    add_row(p, 0, vec({1e8, 0.0}), -kInf, 0.5e8);
    add_row(p, 1, vec({0.0, 1e-8}), -kInf, 0.25e-8);
    p.g << -2.0, -2.0;
    out.push_back(entry("huge_and_tiny_row_norms", p, ok, vec({0.5, 0.25})));
  }
  {  // A curvature of 1e-8 along x2 sends the unconstrained optimum to 1e8; the box stops it.
    QpProblem p = blank(2, 1);
    p.H.diagonal() << 1.0, 1e-8;
    p.g << 0.0, -1.0;
    add_row(p, 0, vec({1.0, -1.0}), -100.0, kInf);
    p.lb = vec({-kInf, -kInf});
    p.ub = vec({kInf, 10.0});
    out.push_back(entry("box_stops_weak_direction", p, ok, vec({0.0, 10.0})));
  }
  {  // One variable, one row and a box.
    QpProblem p = blank(1, 1);
    p.H(0, 0) = 2.0;
    p.g << -4.0;
    add_row(p, 0, vec({3.0}), -kInf, 3.0);
    p.lb = vec({-5.0});
    p.ub = vec({5.0});
    out.push_back(entry("one_variable", p, ok, vec({1.0})));
  }
  {  // Two-sided row held at its lower side.
    QpProblem p = blank(1, 1);
    p.g << 5.0;
    add_row(p, 0, vec({1.0}), -1.0, 1.0);
    out.push_back(entry("two_sided_row_at_lower_side", p, ok, vec({-1.0})));
  }
  {  // Rows with no finite side and a row of zeros whose bounds admit 0 change nothing.
    QpProblem p = blank(2, 2);
    add_row(p, 0, vec({1.0, 2.0}), -kInf, kInf);
    add_row(p, 1, vec({0.0, 0.0}), -1.0, 1.0);
    p.g << -1.0, 2.0;
    out.push_back(entry("rows_without_effect", p, ok, vec({1.0, -2.0})));
  }
  {  // m = 0 and an empty box: the unconstrained optimum of a coupled H.
    QpProblem p = blank(2, 0);
    p.H << 2.0, 1.0, 1.0, 2.0;
    p.g << -3.0, -3.0;
    p.A.resize(0, 0);
    out.push_back(entry("no_rows_coupled_H", p, ok, vec({1.0, 1.0})));
  }
  for (std::uint64_t seed : {11u, 12u, 13u}) {  // random feasible problems with equality rows
    RandomProblemSpec spec;
    spec.n = 5;
    spec.m = 12;
    spec.equality_fraction = 0.2;
    CatalogueProblem c = random_feasible_problem(seed, spec);
    c.name = "random_with_equalities_" + std::to_string(seed);
    out.push_back(c);
  }
  {  // Random rows with norms spread over 1e-6 .. 1e6.
    RandomProblemSpec spec;
    spec.m = 30;
    spec.log10_row_scale_spread = 6.0;
    CatalogueProblem c = random_feasible_problem(21, spec);
    c.name = "random_row_scales_1e6";
    out.push_back(c);
  }
  return out;
}

std::vector<CatalogueProblem> infeasible_problems() {
  std::vector<CatalogueProblem> out;
  const auto inf = QpStatus::kInfeasible;
  {
    QpProblem p = blank(2, 2);
    add_row(p, 0, vec({1.0, 0.0}), 1.0, kInf);
    add_row(p, 1, vec({1.0, 0.0}), -kInf, 0.0);
    out.push_back(entry("x1_at_least_1_and_at_most_0", p, inf));
  }
  {
    QpProblem p = blank(2, 1);
    add_row(p, 0, vec({1.0, 1.0}), 3.0, kInf);
    p.lb = Eigen::VectorXd::Zero(2);
    p.ub = Eigen::VectorXd::Ones(2);
    out.push_back(entry("box_against_row", p, inf));
  }
  {
    QpProblem p = blank(1, 1);
    p.lb = vec({-1.0});
    p.ub = vec({1.0});
    add_row(p, 0, vec({1.0}), 5.0, 5.0);
    out.push_back(entry("equality_row_outside_box", p, inf));
  }
  {  // Any two of the three rows can hold together, all three cannot.
    QpProblem p = blank(2, 3);
    add_row(p, 0, vec({1.0, 0.0}), 0.0, kInf);
    add_row(p, 1, vec({0.0, 1.0}), 0.0, kInf);
    add_row(p, 2, vec({1.0, 1.0}), -kInf, -1.0);
    p.g << 1.0, -2.0;
    out.push_back(entry("three_rows_pairwise_feasible", p, inf));
  }
  {  // The same in three variables, where the third row is not a vertex of the other two.
    QpProblem p = blank(3, 3);
    add_row(p, 0, vec({1.0, 0.0, 0.0}), 0.0, kInf);
    add_row(p, 1, vec({0.0, 1.0, 0.0}), 0.0, kInf);
    add_row(p, 2, vec({1.0, 1.0, 0.0}), -kInf, -1.0);
    p.g << -1.0, -1.0, 3.0;
    out.push_back(entry("three_rows_pairwise_feasible_3d", p, inf));
  }
  {
    QpProblem p = blank(2, 2);
    add_row(p, 0, vec({1.0, 1.0}), 1.0, 1.0);
    add_row(p, 1, vec({1.0, 1.0}), 2.0, 2.0);
    out.push_back(entry("inconsistent_equalities", p, inf));
  }
  {
    QpProblem p = blank(2, 1);
    add_row(p, 0, vec({0.0, 0.0}), 1.0, kInf);
    out.push_back(entry("zero_row_excluding_zero", p, inf));
  }
  for (std::uint64_t seed : {31u, 32u, 33u, 34u}) {
    RandomProblemSpec spec;
    spec.m = 15;
    CatalogueProblem base = random_feasible_problem(seed, spec);
    QpProblem p = base.problem;
    // Append a'x >= c + 1 and (written with another scale and sign) a'x <= c + 0.5.
    const Eigen::Index m = p.A.rows();
    p.A.conservativeResize(m + 2, Eigen::NoChange);
    p.lbA.conservativeResize(m + 2);
    p.ubA.conservativeResize(m + 2);
    const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(p.num_vars(), 1.0, 2.0);
    const double at = a.dot(base.feasible_point);
    add_row(p, static_cast<int>(m), a, at + 1.0, kInf);
    add_row(p, static_cast<int>(m + 1), -0.5 * a, -0.5 * (at + 0.5), kInf);
    out.push_back(entry("random_with_contradicting_pair_" + std::to_string(seed), p, inf));
  }
  return out;
}

std::vector<CatalogueProblem> invalid_problems() {
  std::vector<CatalogueProblem> out;
  const auto bad = QpStatus::kInvalidInput;
  auto base = [] {
    QpProblem p = blank(2, 1);
    add_row(p, 0, vec({1.0, 1.0}), -1.0, 1.0);
    p.lb = vec({-1.0, -1.0});
    p.ub = vec({1.0, 1.0});
    return p;
  };
  { QpProblem p = base(); p.H(0, 1) = p.H(1, 0) = kNaN; out.push_back(entry("nan_in_H", p, bad)); }
  { QpProblem p = base(); p.H(1, 1) = kInf; out.push_back(entry("inf_in_H", p, bad)); }
  { QpProblem p = base(); p.g[1] = kInf; out.push_back(entry("inf_in_g", p, bad)); }
  { QpProblem p = base(); p.g[0] = kNaN; out.push_back(entry("nan_in_g", p, bad)); }
  { QpProblem p = base(); p.A(0, 1) = kNaN; out.push_back(entry("nan_in_A", p, bad)); }
  { QpProblem p = base(); p.A(0, 0) = -kInf; out.push_back(entry("inf_in_A", p, bad)); }
  { QpProblem p = base(); p.lb[0] = 2.0; out.push_back(entry("lb_above_ub", p, bad)); }
  { QpProblem p = base(); p.lbA[0] = 3.0; out.push_back(entry("lbA_above_ubA", p, bad)); }
  { QpProblem p = base(); p.lbA[0] = kInf; p.ubA[0] = kInf; out.push_back(entry("lbA_plus_inf", p, bad)); }
  { QpProblem p = base(); p.ubA[0] = kNaN; out.push_back(entry("nan_in_ubA", p, bad)); }
  { QpProblem p = base(); p.ub[1] = kNaN; out.push_back(entry("nan_in_ub", p, bad)); }
  { QpProblem p = base(); p.g.resize(3); p.g.setZero(); out.push_back(entry("g_wrong_size", p, bad)); }
  { QpProblem p = base(); p.A.resize(1, 3); p.A.setOnes(); out.push_back(entry("A_wrong_columns", p, bad)); }
  { QpProblem p = base(); p.lbA.resize(2); p.lbA.setZero(); out.push_back(entry("lbA_wrong_size", p, bad)); }
  { QpProblem p = base(); p.lb.resize(1); p.lb.setZero(); out.push_back(entry("lb_wrong_size", p, bad)); }
  { QpProblem p = base(); p.H.resize(2, 3); p.H.setIdentity(); out.push_back(entry("H_not_square", p, bad)); }
  { QpProblem p = base(); p.H.resize(0, 0); p.g.resize(0); out.push_back(entry("no_variables", p, bad)); }
  { QpProblem p = base(); p.H(1, 1) = -1.0; out.push_back(entry("H_indefinite", p, bad)); }
  { QpProblem p = base(); p.H << 1.0, 1.0, 1.0, 1.0; out.push_back(entry("H_singular", p, bad)); }
  { QpProblem p = base(); p.H(0, 1) = 0.5; out.push_back(entry("H_not_symmetric", p, bad)); }
  return out;
}

std::vector<CatalogueProblem> all_catalogue_problems() {
  std::vector<CatalogueProblem> out = hand_made_feasible_problems();
  for (auto& c : infeasible_problems()) out.push_back(std::move(c));
  for (auto& c : invalid_problems()) out.push_back(std::move(c));
  return out;
}

}  // namespace semsafe::qp::testing
