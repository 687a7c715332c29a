// Builds the filter's QP from the step's constraint rows, apart from solving it:
//   variables x = (u (7), s_sem, s_env);   minimise 1/2 x'Hx + g'x
//   H_uu = 2 I + 2 dt^2 (w1 + w2) J_o'J_o,   g_u = -2 u_cmd - 2 w1 dt J_o' e
//     (= |u - u_cmd|^2 + w1 |e - J_o u dt|^2 + w2 |J_o u dt|^2 up to a constant, e = log(R_des R')^v)
//   rows: a u (+ s_kind for relaxed kinds) >= b,   box: velocity limits, 0 <= s <= 0 or +inf.
// Problems are preallocated in buckets of 16, 32, 64, ... rows (unused rows are zero with no
// bound), so building and solving never allocate after reserve().
#pragma once

#include <Eigen/Core>

#include <vector>

#include "filter/barriers/constraint_rows.h"
#include "filter/barriers/joint_velocity_bounds.h"
#include "filter/qp/dense_qp.h"

namespace semsafe::filter {

inline constexpr int kQpVars = 9;   // u (7), s_sem, s_env
inline constexpr int kSlackSem = 7;
inline constexpr int kSlackEnv = 8;

enum class Relaxation { kNone, kSemantic, kSemanticAndEnvironment };

struct QpCost {
  Vector7d u_cmd = Vector7d::Zero();
  Eigen::Matrix<double, 7, 7> H_rot = Eigen::Matrix<double, 7, 7>::Zero();   // 2 dt^2 (w1 + w2) J_o'J_o
  Vector7d g_rot = Vector7d::Zero();                                         // -2 w1 dt J_o' e
};

struct SlackPenalty { double linear_sem, quadratic_sem, linear_env, quadratic_env; };

class QpBuilder {
 public:
  // Buckets up to at least max_rows rows; also sizes the solver's workspace and one result per bucket.
  void reserve(int max_rows, qp::DenseQpSolver& solver);

  // Fills the smallest bucket that holds rows.size() rows; returns its index. rhs_offset (may be
  // null) is added to each row's b (the filter's sampling correction).
  int build(const ConstraintRows& rows, const QpCost& cost, const VelocityBox& box, Relaxation relax,
            const SlackPenalty& penalty, const Eigen::VectorXd* rhs_offset = nullptr);

  const qp::QpProblem& problem(int bucket) const { return problems_[bucket]; }
  qp::QpResult& result(int bucket) { return results_[bucket]; }
  int bucket_rows(int bucket) const { return problems_[bucket].num_rows(); }

 private:
  std::vector<qp::QpProblem> problems_;
  std::vector<qp::QpResult> results_;
  std::vector<int> filled_;   // rows written by the last build of each bucket (to clear them lazily)
};

}  // namespace semsafe::filter
