#include "filter/qp/dense_qp.h"

#include <chrono>

#include "filter/qp/goldfarb_idnani.h"
#include "filter/qp/qp_input_check.h"

namespace semsafe::qp {

const char* to_string(QpStatus s) {
  switch (s) {
    case QpStatus::kOptimal: return "optimal";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kIterationLimit: return "iteration_limit";
    case QpStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

void QpResult::resize(int n, int m) {
  x.resize(n);
  y_rows.resize(m);
  y_box.resize(n);
  active_set.resize(n);
  active_side.resize(static_cast<Eigen::Index>(m) + n);
}

struct DenseQpSolver::Workspace {
  detail::GoldfarbIdnani engine;
};

void DenseQpSolver::WorkspaceDeleter::operator()(Workspace* w) const { delete w; }

DenseQpSolver::DenseQpSolver(QpSettings settings) : settings_(settings), ws_(new Workspace) {}

void DenseQpSolver::reserve(int n, int m) { ws_->engine.reserve(n, m); }

void DenseQpSolver::reset_warm_start() { ws_->engine.forget_warm_start(); }

namespace {

void size_result_for(const QpProblem& problem, QpResult& result) {
  const int n = problem.num_vars() > 0 ? problem.num_vars() : 0;
  const int m = problem.num_rows() > 0 ? problem.num_rows() : 0;
  if (result.x.size() != n || result.y_rows.size() != m || result.y_box.size() != n ||
      result.active_set.size() != n || result.active_side.size() != m + n) {
    result.resize(n, m);
  }
}

// A rejected problem yields zeros, never stale or NaN numbers.
void clear_result(QpResult& result) {
  result.x.setZero();
  result.y_rows.setZero();
  result.y_box.setZero();
  result.active_set.setConstant(-1);
  result.active_side.setZero();
  result.num_active = 0;
  result.iterations = 0;
  result.objective = 0.0;
}

double objective_of(const QpProblem& problem, const Eigen::VectorXd& x) {
  const int n = problem.num_vars();
  double f = 0.0;
  for (int j = 0; j < n; ++j) {
    double hx = 0.0;
    for (int i = 0; i < n; ++i) hx += problem.H(i, j) * x[i];
    f += x[j] * (0.5 * hx + problem.g[j]);
  }
  return f;
}

}  // namespace

void DenseQpSolver::solve(const QpProblem& problem, QpResult& result) {
  const auto start = std::chrono::steady_clock::now();
  size_result_for(problem, result);
  result.detail = "";
  result.detail_index = -1;

  const detail::InputCheck check = detail::check_problem(problem);
  detail::GiOutcome outcome;
  if (!check.ok) {
    outcome.status = QpStatus::kInvalidInput;
    outcome.detail = check.detail;
    outcome.detail_index = check.index;
  } else {
    outcome = ws_->engine.solve(problem, settings_, settings_.warm_start);
  }

  result.status = outcome.status;
  result.detail = outcome.detail;
  result.detail_index = outcome.detail_index;
  if (outcome.status == QpStatus::kInvalidInput) {
    clear_result(result);
  } else {
    ws_->engine.write_result(result);
    result.objective = objective_of(problem, result.x);
  }
  if (outcome.status != QpStatus::kOptimal) ws_->engine.forget_warm_start();
  const auto stop = std::chrono::steady_clock::now();
  result.solve_time_us = std::chrono::duration<double, std::micro>(stop - start).count();
}

QpResult DenseQpSolver::solve(const QpProblem& problem) {
  QpResult result;
  solve(problem, result);
  return result;
}

}  // namespace semsafe::qp
