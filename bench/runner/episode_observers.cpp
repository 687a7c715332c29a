#include "bench/runner/episode_observers.h"

#include <cmath>
#include <limits>

#include "robot/mujoco_backend.h"

namespace semsafe::runner {
namespace {

using filter::Vector7d;

std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// A barrier that cannot be evaluated (NaN) counts as violated in the statistics, never as far away.
double nan_as_violated(double h) { return std::isnan(h) ? -std::numeric_limits<double>::infinity() : h; }

// Smallest semantic or environment h in group_h (the barriers the audit found going negative).
double min_sem_env(const filter::SafetyFilter& f, const std::vector<double>& group_h) {
  const filter::KindMinima m = filter::kind_minima(f.group_names(), group_h);
  return std::min(m.sem, m.env);
}

nlohmann::json bool_joints(const std::array<bool, 7>& b) {
  nlohmann::json out = nlohmann::json::array();
  for (int j = 0; j < 7; ++j)
    if (b[j]) out.push_back(j + 1);
  return out;
}

// How the simulated servos got to this step: which joints saturated, touched a limit, had their
// reference clamped; arm contacts. Empty for other backends.
nlohmann::json servo_diagnostics(const robot::RobotBackend& backend) {
  const auto* mj = dynamic_cast<const robot::MujocoBackend*>(&backend);
  if (!mj) return nlohmann::json::object();
  const auto& d = mj->last_tick();
  nlohmann::json out = {{"saturated", bool_joints(d.saturated)}, {"at_limit", bool_joints(d.at_limit)},
                        {"ref_clamped", bool_joints(d.reference_clamped)}, {"ctrl_clamped", bool_joints(d.ctrl_clamped)},
                        {"force_ratio", std::vector<double>(d.max_force_ratio.begin(), d.max_force_ratio.end())},
                        {"contacts", d.arm_contacts}};
  if (!d.first_contact.empty()) {
    out["contact"] = d.first_contact;
    out["contact_in_a"] = d.contact_in_a;
    out["contact_in_b"] = d.contact_in_b;
  }
  return out;
}

}  // namespace

void GroundTruthObserver::on_step(const loop::StepRecord& r) {
  last_ = checker_.check(r.obs.q);
  counts_.add(last_);
  closest_m_ = std::min(closest_m_, checker_.semantic_clearance_m());
}

void EpisodeStatsObserver::on_step(const loop::StepRecord& r) {
  const Eigen::Matrix3d& R = r.obs.tcp_rotation;
  if (r.obs.step == 0) {
    R_prev_ = R;
    tcp_prev_ = r.obs.tcp;
  }
  tcp_path_m += (r.obs.tcp - tcp_prev_).norm();
  tcp_prev_ = r.obs.tcp;
  omega_ = Eigen::AngleAxisd(R * R_prev_.transpose()).angle() / dt_s_;
  R_prev_ = R;
  if (r.obs.step > 0) angular_speed.push_back(omega_);
  if (r.filter_result) {
    relaxed += r.filter_result->status == filter::FilterStatus::kRelaxed;
    safe_stops += r.filter_result->status == filter::FilterStatus::kSafeStop;
    solve_us.push_back(r.filter_result->solve_us);
    step_us.push_back(r.filter_result->step_us);
  }
  if (r.status == loop::StepStatus::kTrackingFault) {
    if (tracking_fault_steps == 0) tracking_fault_t_s = r.obs.t_s;
    ++tracking_fault_steps;
  }
  operator_stops += r.operator_stop;
  deviation.push_back((r.u_sent - r.u_cmd).norm());
  if (time_to_goal_s < 0 && op_.finished()) time_to_goal_s = r.obs.t_s;
  if (r.reported_h)
    for (size_t g = 0; g < reported_.group_names().size(); ++g)
      barriers.add(reported_.group_names()[g], nan_as_violated((*r.reported_h)[g]));
}

StepLogObserver::StepLogObserver(const std::string& path, const filter::SafetyFilter& reported,
                                 const EpisodeStatsObserver& stats, const GroundTruthObserver* truth,
                                 const robot::RobotBackend& backend, std::vector<std::string> warnings)
    : log_(path), reported_(reported), stats_(stats), truth_(truth), backend_(backend),
      warnings_(std::move(warnings)), dt_s_(backend.control_period_s()),
      h_ideal_next_(std::numeric_limits<double>::quiet_NaN()) {}

void StepLogObserver::on_step(const loop::StepRecord& r) {
  const int step = r.obs.step;
  const std::vector<double>& group_h = *r.reported_h;
  nlohmann::json row;
  row["t"] = r.obs.t_s;
  row["q"] = to_std(r.obs.q);
  row["tcp"] = {r.obs.tcp.x(), r.obs.tcp.y(), r.obs.tcp.z()};
  const Eigen::Quaterniond quat(r.obs.tcp_rotation);
  row["tcp_quat"] = {quat.w(), quat.x(), quat.y(), quat.z()};
  row["tcp_angular_speed"] = stats_.last_angular_speed_rad_s();
  row["u_cmd"] = to_std(r.u_cmd);
  row["u_cert"] = to_std(r.u_sent);
  row["dq"] = to_std(r.obs.dq);
  // Every row has the same fields (null before the first tick).
  row["track_err_inf"] = step > 0 ? nlohmann::json((r.obs.dq - u_sent_prev_).lpNorm<Eigen::Infinity>()) : nullptr;
  row["h_ideal_err"] = step > 0 ? nlohmann::json(min_sem_env(reported_, group_h) - h_ideal_next_) : nullptr;
  row["servo"] = servo_diagnostics(backend_);
  reported_.evaluate(r.obs.q + r.u_sent * dt_s_, group_h_ideal_);
  h_ideal_next_ = min_sem_env(reported_, group_h_ideal_);
  u_sent_prev_ = r.u_sent;
  row["operator_stop"] = r.operator_stop ? nlohmann::json(r.stop_reason) : nlohmann::json(nullptr);
  row["compute_us"] = r.compute_us;   // IK + filter + monitor (LoopTiming counts the late ones)
  row["operator_us"] = r.operator_us;
  if (const filter::FilterResult* f = r.filter_result) {
    const bool fault = r.status == loop::StepStatus::kTrackingFault;
    row["status"] = fault ? "tracking_fault" : filter::to_string(f->status);
    if (fault) row["reason"] = filter::to_string(r.tracking->fault());
    else if (f->status != filter::FilterStatus::kCertified) row["reason"] = f->reason;
    if (r.tracking)
      row["track_mean_err"] = std::isnan(r.tracking->last_velocity_error())
                                  ? nlohmann::json(nullptr)
                                  : nlohmann::json(r.tracking->last_velocity_error());
    row["u_filter"] = to_std(f->u_cert);
    row["slack_sem"] = f->slack_sem;
    row["slack_env"] = f->slack_env;
    row["solve_us"] = f->solve_us;
    row["candidates"] = f->num_candidates;
    nlohmann::json active = nlohmann::json::array();
    for (const auto& rep : f->rows)
      if (rep.active) active.push_back(*rep.name);
    row["active"] = active;
  }
  for (size_t g = 0; g < reported_.group_names().size(); ++g) row[reported_.group_names()[g]] = group_h[g];
  if (truth_) row["violates"] = truth_->last().kinds();
  if (step == 0 && !warnings_.empty()) row["warnings"] = warnings_;   // the log says what the summary says
  log_.write(row);
}

}  // namespace semsafe::runner
