#include "filter/qp_builder.h"

#include <limits>
#include <stdexcept>

namespace semsafe::filter {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kSmallestBucket = 16;
}  // namespace

void QpBuilder::reserve(int max_rows, qp::DenseQpSolver& solver) {
  problems_.clear();
  results_.clear();
  filled_.clear();
  int m = kSmallestBucket;
  for (;;) {
    qp::QpProblem p;
    p.H.setZero(kQpVars, kQpVars);
    p.g.setZero(kQpVars);
    p.A.setZero(m, kQpVars);
    p.lbA.setConstant(m, -kInf);
    p.ubA.setConstant(m, kInf);
    p.lb.setZero(kQpVars);
    p.ub.setZero(kQpVars);
    problems_.push_back(std::move(p));
    results_.emplace_back();
    results_.back().resize(kQpVars, m);
    filled_.push_back(0);
    if (m >= max_rows) break;
    m *= 2;
  }
  solver.reserve(kQpVars, m);
}

int QpBuilder::build(const ConstraintRows& rows, const QpCost& cost, const VelocityBox& box, Relaxation relax,
                     const SlackPenalty& penalty, const Eigen::VectorXd* rhs_offset) {
  int bucket = 0;
  while (bucket_rows(bucket) < rows.size()) {
    if (++bucket == static_cast<int>(problems_.size())) throw std::length_error("QpBuilder: more rows than reserved");
  }
  qp::QpProblem& p = problems_[bucket];

  p.H.setZero();
  p.H.topLeftCorner<7, 7>() = 2.0 * Eigen::Matrix<double, 7, 7>::Identity() + cost.H_rot;
  p.H(kSlackSem, kSlackSem) = 2.0 * penalty.quadratic_sem;
  p.H(kSlackEnv, kSlackEnv) = 2.0 * penalty.quadratic_env;
  p.g.head<7>() = -2.0 * cost.u_cmd + cost.g_rot;
  p.g[kSlackSem] = penalty.linear_sem;
  p.g[kSlackEnv] = penalty.linear_env;

  p.lb.head<7>() = box.lower;
  p.ub.head<7>() = box.upper;
  p.lb[kSlackSem] = p.lb[kSlackEnv] = 0.0;
  const bool relax_sem = relax != Relaxation::kNone;
  const bool relax_env = relax == Relaxation::kSemanticAndEnvironment;
  p.ub[kSlackSem] = relax_sem ? kInf : 0.0;
  p.ub[kSlackEnv] = relax_env ? kInf : 0.0;

  const int n = rows.size();
  for (int i = 0; i < n; ++i) {
    p.A.block<1, 7>(i, 0) = rows.row(i);
    const BarrierKind kind = rows.info(i).kind;
    p.A(i, kSlackSem) = kind == BarrierKind::kSemantic ? 1.0 : 0.0;
    p.A(i, kSlackEnv) = kind == BarrierKind::kEnvironment ? 1.0 : 0.0;
    p.lbA[i] = rows.rhs(i) + (rhs_offset ? (*rhs_offset)[i] : 0.0);
  }
  // Rows left over from a larger previous build become empty (zero, unbounded: ignored by the solver).
  for (int i = n; i < filled_[bucket]; ++i) {
    p.A.row(i).setZero();
    p.lbA[i] = -kInf;
  }
  filled_[bucket] = n;
  return bucket;
}

}  // namespace semsafe::filter
