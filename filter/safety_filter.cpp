#include "filter/safety_filter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "filter/barriers/joint_position_barrier.h"
#include "filter/stop_ramp.h"
#include "filter/barriers/self_collision_barrier.h"

namespace semsafe::filter {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A certified solution may miss a row or the box by at most this (the solver's tolerances are far
// tighter; this only catches a broken solution).
constexpr double kAcceptTol = 1e-6;

qp::QpSettings qp_settings(const FilterSettings& s) {
  qp::QpSettings q;
  q.max_iterations = s.qp_max_iterations;
  q.warm_start = true;
  return q;
}

const FilterSettings& validated(const FilterSettings& s) {
  s.validate();
  return s;
}

HeldObject held_for_semantic(const HeldObject& held, bool use_points) {
  HeldObject h = held;
  if (!use_points) h.points_tcp.clear();
  return h;
}

}  // namespace

const char* to_string(FilterStatus s) {
  switch (s) {
    case FilterStatus::kCertified: return "certified";
    case FilterStatus::kRelaxed: return "relaxed";
    case FilterStatus::kSafeStop: return "safe_stop";
  }
  return "unknown";
}

SafetyFilter::SafetyFilter(const FilterSettings& settings, const FilterScene& scene)
    : settings_(validated(settings)),
      kin_(scene.base),
      kin_next_(scene.base),
      spheres_(scene.held, RobotSpheres::kWithBaseCover),
      spheres_next_(scene.held, RobotSpheres::kWithBaseCover),
      solver_(qp_settings(settings)) {
  if (!scene.w_rot.allFinite() || (scene.w_rot.array() < 0.0).any()) throw SettingsError("filter scene: w_rot must be finite and >= 0");
  w_rot_ = scene.w_rot;
  if (!scene.semantic.empty()) {
    barriers_.push_back(std::make_unique<SemanticBarrier>(scene.semantic, held_for_semantic(scene.held, settings_.held_points_semantic)));
  }
  if (!scene.environment.empty()) {
    barriers_.push_back(std::make_unique<EnvironmentCollisionBarrier>(scene.environment, spheres_, settings_.env_activation_m));
  }
  barriers_.push_back(std::make_unique<SelfCollisionBarrier>(spheres_, settings_.alpha_self, settings_.self_activation_m));
  barriers_.push_back(std::make_unique<JointPositionBarrier>(settings_.alpha_lim, settings_.joint_margin_rad));
  for (auto& b : barriers_) {
    b->set_index(static_cast<int>(&b - barriers_.data()));
    b->set_group_offset(static_cast<int>(group_names_.size()));
    group_names_.insert(group_names_.end(), b->group_names().begin(), b->group_names().end());
    max_rows_ += b->max_rows();
  }
  rows_.reserve(max_rows_);
  rhs_offset_.setZero(max_rows_);
  builder_.reserve(max_rows_, solver_);
  penalty_ = {settings_.slack_linear_sem, settings_.slack_quadratic_sem, settings_.slack_linear_env, settings_.slack_quadratic_env};
}

SafetyFilter::~SafetyFilter() = default;

FilterResult SafetyFilter::make_result() const {
  FilterResult r;
  r.rows.reserve(static_cast<std::size_t>(max_rows_));
  r.group_h.assign(group_names_.size(), kInf);
  return r;
}

FilterResult SafetyFilter::certify(const Vector7d& q, const Vector7d& u_cmd) {
  FilterResult r = make_result();
  certify(q, u_cmd, r);
  return r;
}

void SafetyFilter::capture_desired_rotation(const Vector7d& q) {
  Fr3Kinematics k(kin_.base());
  k.update(q);
  set_desired_rotation(k.rotation(kFrameTcp));
}

void SafetyFilter::reset() {
  u_prev_.setZero();
  solver_.reset_warm_start();
}

void SafetyFilter::evaluate(const Vector7d& q, std::vector<double>& group_h) const {
  Fr3Kinematics k(kin_.base());
  k.update(q);
  RobotSpheres s = spheres_;
  s.update(k);
  group_h.assign(group_names_.size(), kInf);
  for (const auto& b : barriers_) b->evaluate(k, s, group_h.data());
}

void SafetyFilter::fill_cost(const Vector7d& u_cmd) {
  cost_.u_cmd = u_cmd;
  if (!(w_rot_.sum() > 0.0)) {
    cost_.H_rot.setZero();
    cost_.g_rot.setZero();
    return;
  }
  Jacobian3 Jo;
  kin_.angular_jacobian(kFrameTcp, Jo);
  const double dt = settings_.dt_s;
  cost_.H_rot.noalias() = (2.0 * dt * dt * (w_rot_[0] + w_rot_[1])) * Jo.transpose() * Jo;
  // e = log(R_des R_cur')^v: the world-frame rotation vector from the current to the desired TCP rotation.
  const Eigen::AngleAxisd error(Eigen::Matrix3d(R_des_ * kin_.rotation(kFrameTcp).transpose()));
  const Eigen::Vector3d e = error.angle() * error.axis();
  cost_.g_rot.noalias() = (-2.0 * w_rot_[0] * dt) * Jo.transpose() * e;
}

// The acceleration box: u within u_prev +- acceleration_scale ddq_max dt. Where it misses the
// velocity box (the position-dependent limit shrank faster), the velocity box wins: the point of
// it nearest to u_prev.
void SafetyFilter::limit_acceleration(VelocityBox& box) const {
  if (!(settings_.acceleration_scale > 0.0)) return;
  for (int j = 0; j < fr3::kDof; ++j) {
    const double dv = settings_.acceleration_scale * fr3::kDdqMax[j] * settings_.dt_s;
    const double lo = std::max(box.lower[j], u_prev_[j] - dv), hi = std::min(box.upper[j], u_prev_[j] + dv);
    if (lo <= hi) {
      box.lower[j] = lo;
      box.upper[j] = hi;
    } else {
      box.lower[j] = box.upper[j] = std::clamp(u_prev_[j], box.lower[j], box.upper[j]);
    }
  }
}

KindMinima kind_minima(const std::vector<std::string>& group_names, const std::vector<double>& group_h) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  KindMinima m{kInf, kInf, kInf, kInf};
  const std::size_t n = std::min(group_names.size(), group_h.size());
  for (std::size_t g = 0; g < n; ++g) {
    const double v = std::isnan(group_h[g]) ? -kInf : group_h[g];
    const std::string& s = group_names[g];
    if (s.rfind("h_sem_", 0) == 0) m.sem = std::min(m.sem, v);
    else if (s.rfind("h_env_", 0) == 0) m.env = std::min(m.env, v);
    else if (s.rfind("h_self_", 0) == 0) m.self = std::min(m.self, v);
    else if (s.rfind("h_lim_", 0) == 0) m.lim = std::min(m.lim, v);
  }
  return m;
}

void SafetyFilter::safe_stop(const char* reason, FilterResult& out) {
  out.u_cert = decelerated(u_prev_, settings_.dt_s);
  out.status = FilterStatus::kSafeStop;
  out.reason = reason;
  ++safe_stops_;
}

void SafetyFilter::report_rows(const qp::QpResult* r, FilterResult& out) const {
  const int n = rows_.size();
  out.rows.resize(static_cast<std::size_t>(n));   // within the capacity reserved by make_result()
  out.num_active = 0;
  for (int i = 0; i < n; ++i) {
    const RowInfo& info = rows_.info(i);
    const bool active = r != nullptr && r->active_side.size() > i && r->active_side[i] != 0;
    out.rows[static_cast<std::size_t>(i)] = RowReport{info.name, info.kind, info.h, active};
    out.num_active += active;
  }
}

SafetyFilter::QpOutcome SafetyFilter::run_qp(Relaxation relax, bool with_offset, FilterResult& out) {
  const int bucket = builder_.build(rows_, cost_, box_, relax, penalty_, with_offset ? &rhs_offset_ : nullptr);
  qp::QpResult& r = builder_.result(bucket);
  solver_.solve(builder_.problem(bucket), r);
  last_result_ = &r;
  out.solve_us += r.solve_time_us;
  out.qp_iterations += r.iterations;
  if (r.status == qp::QpStatus::kInfeasible) return QpOutcome::kInfeasible;
  if (r.status == qp::QpStatus::kIterationLimit) return QpOutcome::kIterationLimit;
  if (r.status != qp::QpStatus::kOptimal) return QpOutcome::kInvalid;
  const Vector7d u = r.x.head<7>();
  const double s_sem = r.x[kSlackSem], s_env = r.x[kSlackEnv];
  bool ok = u.allFinite() && std::isfinite(s_sem) && std::isfinite(s_env);
  ok = ok && ((u - box_.lower).array() >= -kAcceptTol).all() && ((box_.upper - u).array() >= -kAcceptTol).all();
  for (int i = 0; ok && i < rows_.size(); ++i) {
    const BarrierKind k = rows_.info(i).kind;
    const double slack = k == BarrierKind::kSemantic ? s_sem : (k == BarrierKind::kEnvironment ? s_env : 0.0);
    const double b = rows_.rhs(i) + (with_offset ? rhs_offset_[i] : 0.0);
    ok = rows_.row(i).dot(u) + slack - b >= -kAcceptTol * (1.0 + std::fabs(b));
  }
  if (!ok) return QpOutcome::kRejected;
  out.u_cert = u;
  out.slack_sem = s_sem;
  out.slack_env = s_env;
  return QpOutcome::kAccepted;
}

// Discrete-time target of a row: h(q + u dt) >= h - dt alpha(h) (= h + dt b). Rows whose
// predicted value falls short are tightened by the shortfall / dt and the QP is solved again.
// A correction that cannot be solved keeps the previous (continuous-time certified) solution.
void SafetyFilter::correct_for_sampling(const Vector7d& q, FilterResult& out) {
  const int n = rows_.size();
  const double dt = settings_.dt_s;
  rhs_offset_.head(n).setZero();
  for (int it = 0; it < settings_.sampling_corrections; ++it) {
    kin_next_.update(q + out.u_cert * dt);
    spheres_next_.update(kin_next_);
    bool tightened = false;
    for (int i = 0; i < n; ++i) {
      const RowInfo& info = rows_.info(i);
      if (info.kind == BarrierKind::kLimit) continue;   // linear in q: no sampling error
      const double target = info.h + dt * (rows_.rhs(i) + rhs_offset_[i]);
      const double next = barriers_[static_cast<std::size_t>(info.barrier)]->row_value(info.tag, kin_next_, spheres_next_);
      const double shortfall = target - next;
      if (shortfall > 1e-12 * (1.0 + std::fabs(target))) {
        rhs_offset_[i] += shortfall / dt;
        tightened = true;
      }
    }
    if (!tightened) return;
    const Vector7d previous = out.u_cert;
    if (run_qp(Relaxation::kNone, true, out) != QpOutcome::kAccepted) {
      out.u_cert = previous;
      out.slack_sem = out.slack_env = 0.0;
      return;
    }
    ++out.sampling_corrections;
    report_rows(last_result_, out);
  }
}

void SafetyFilter::solve_all(const Vector7d& q, FilterResult& out) {
  bool has_sem = false, has_env = false;
  for (int i = 0; i < rows_.size(); ++i) {
    has_sem |= rows_.info(i).kind == BarrierKind::kSemantic;
    has_env |= rows_.info(i).kind == BarrierKind::kEnvironment;
  }
  const Relaxation stages[] = {Relaxation::kNone, Relaxation::kSemantic, Relaxation::kSemanticAndEnvironment};
  for (Relaxation relax : stages) {
    if (relax == Relaxation::kSemantic && !has_sem) continue;
    if (relax == Relaxation::kSemanticAndEnvironment && !has_env) continue;
    const QpOutcome outcome = run_qp(relax, false, out);
    if (outcome == QpOutcome::kInfeasible) continue;
    if (outcome != QpOutcome::kAccepted) {
      safe_stop(outcome == QpOutcome::kIterationLimit ? "QP iteration limit"
                : outcome == QpOutcome::kInvalid      ? "invalid QP (non-finite barrier or cost)"
                                                      : "QP solution failed the acceptance check",
                out);
      report_rows(nullptr, out);
      return;
    }
    const qp::QpResult* first = last_result_;
    if (relax == Relaxation::kNone) {
      out.status = FilterStatus::kCertified;
      report_rows(first, out);   // active set of the continuous-time problem
      correct_for_sampling(q, out);
    } else {
      out.status = FilterStatus::kRelaxed;
      out.reason = relax == Relaxation::kSemantic ? "semantic rows relaxed" : "semantic and environment rows relaxed";
      ++relaxed_steps_;
      report_rows(first, out);
    }
    return;
  }
  safe_stop("infeasible with semantic and environment rows relaxed", out);
  report_rows(nullptr, out);
}

void SafetyFilter::certify(const Vector7d& q, const Vector7d& u_cmd, FilterResult& out) {
  const auto start = std::chrono::steady_clock::now();
  out.rows.clear();
  if (out.group_h.size() != group_names_.size()) out.group_h.assign(group_names_.size(), kInf);
  std::fill(out.group_h.begin(), out.group_h.end(), kInf);
  out.num_candidates = out.num_active = out.qp_iterations = out.sampling_corrections = 0;
  out.slack_sem = out.slack_env = out.solve_us = 0.0;
  out.reason = "";

  if (!q.allFinite()) {
    safe_stop("non-finite joint positions", out);
  } else if (!u_cmd.allFinite()) {
    safe_stop("non-finite command", out);
  } else {
    kin_.update(q);
    if (!has_R_des_) set_desired_rotation(kin_.rotation(kFrameTcp));
    spheres_.update(kin_);
    box_ = joint_velocity_bounds(q, settings_.velocity_scale);
    limit_acceleration(box_);
    rows_.begin(box_.lower, box_.upper);
    BarrierStep step{kin_, spheres_, rows_, out.group_h.data()};
    for (const auto& b : barriers_) b->append_rows(step);
    out.num_candidates = rows_.candidates();
    fill_cost(u_cmd);
    solve_all(q, out);
  }
  u_prev_ = out.u_cert;
  out.step_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace semsafe::filter
