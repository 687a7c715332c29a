#include "loop/control_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "filter/stop_ramp.h"

namespace semsafe::loop {
namespace {

Vector7d to_vec(const robot::Joints& a) { return Eigen::Map<const Vector7d>(a.data()); }
robot::Joints to_joints(const Vector7d& v) {
  robot::Joints a;
  for (int j = 0; j < 7; ++j) a[j] = v[j];
  return a;
}

StepStatus status_of(filter::FilterStatus s) {
  switch (s) {
    case filter::FilterStatus::kCertified: return StepStatus::kCertified;
    case filter::FilterStatus::kRelaxed: return StepStatus::kRelaxed;
    case filter::FilterStatus::kSafeStop: return StepStatus::kSafeStop;
  }
  return StepStatus::kSafeStop;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::round(p * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// A real arm's clock that moved on by more than this many periods between two steps missed one.
constexpr double kMissedDeadlinePeriods = 1.5;

}  // namespace

Command Command::of_twist(const Twist& t) {
  Command c;
  c.kind = Kind::kTwist;
  c.twist = t;
  return c;
}

Command Command::of_joint_velocity(const Vector7d& dq_rad_s) {
  Command c;
  c.kind = Kind::kJointVelocity;
  c.dq = dq_rad_s;
  return c;
}

Command Command::stop(std::string why) {
  Command c;
  c.kind = Kind::kStop;
  c.reason = std::move(why);
  return c;
}

const char* to_string(Command::Kind k) {
  switch (k) {
    case Command::Kind::kTwist: return "twist";
    case Command::Kind::kJointVelocity: return "joint_velocity";
    case Command::Kind::kStop: return "stop";
  }
  return "stop";
}

const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::kUnfiltered: return "unfiltered";
    case StepStatus::kCertified: return "certified";
    case StepStatus::kRelaxed: return "relaxed";
    case StepStatus::kSafeStop: return "safe_stop";
    case StepStatus::kTrackingFault: return "tracking_fault";
  }
  return "safe_stop";
}

ControlLoop::ControlLoop(const LoopParts& parts, const LoopSettings& settings)
    : parts_(parts), settings_(settings), dt_s_(0.0), ik_(settings.ik) {
  if (!parts_.backend) throw std::invalid_argument("control loop: no robot backend");
  dt_s_ = parts_.backend->control_period_s();
  if (parts_.filter) {
    result_ = parts_.filter->make_result();
    if (settings_.enforce && settings_.tracking_monitor) tracking_.emplace(settings_.tracking);
  }
}

void ControlLoop::add_observer(StepObserver& observer) { observers_.push_back(&observer); }

Observation ControlLoop::observe() {
  const robot::JointState state = parts_.backend->read_state();
  Observation obs;
  obs.step = step_;
  obs.t_s = state.time_s;
  obs.q = to_vec(state.q);
  obs.dq = to_vec(state.dq);
  kin_.update(obs.q);
  obs.tcp = kin_.origin(filter::kFrameTcp);
  obs.tcp_rotation = kin_.rotation(filter::kFrameTcp);
  return obs;
}

const StepRecord& ControlLoop::step(Operator& op) { return step_with(&op, nullptr); }
const StepRecord& ControlLoop::step(const Command& command) { return step_with(nullptr, &command); }

void ControlLoop::run(Operator& op, int steps) {
  for (int k = 0; k < steps; ++k) step(op);
}

Vector7d ControlLoop::uncertified(const Command& command, const Observation& obs) {
  switch (command.kind) {
    case Command::Kind::kTwist: {
      filter::Vector6d xdot;
      xdot << command.twist.linear, command.twist.angular;
      return ik_.solve(obs.q, xdot);
    }
    case Command::Kind::kJointVelocity: return command.dq;
    case Command::Kind::kStop: return filter::decelerated(u_prev_sent_, dt_s_);
  }
  return filter::decelerated(u_prev_sent_, dt_s_);
}

const StepRecord& ControlLoop::step_with(Operator* op, const Command* given) {
  using Clock = std::chrono::steady_clock;
  StepRecord& r = record_;
  r.obs = observe();
  r.tick_interval_s = step_ > 0 ? r.obs.t_s - prev_t_s_ : 0.0;
  prev_t_s_ = r.obs.t_s;

  // The operator's time (a stream operator waits for its client) is apart from the loop's own.
  const auto t_operator = Clock::now();
  Command command = op ? op->command(r.obs, dt_s_) : *given;
  const auto t0 = Clock::now();
  r.operator_us = std::chrono::duration<double, std::micro>(t0 - t_operator).count();
  // A joint velocity that is not finite never reaches the filter's cost or the backend.
  if (command.kind == Command::Kind::kJointVelocity && !command.dq.allFinite())
    command = Command::stop("operator sent a non-finite joint velocity");
  r.command_kind = command.kind;
  r.operator_stop = command.kind == Command::Kind::kStop;
  r.stop_reason = command.reason;
  r.u_cmd = uncertified(command, r.obs);

  Vector7d u = r.u_cmd;
  r.filter_result = nullptr;
  r.status = StepStatus::kUnfiltered;
  r.enforced = parts_.filter && settings_.enforce;
  if (parts_.filter) {
    parts_.filter->certify(r.obs.q, r.u_cmd, result_);
    if (settings_.enforce) u = result_.u_cert;
    r.filter_result = &result_;
    r.status = status_of(result_.status);
  }
  r.reported_h = nullptr;
  if (parts_.reported) {
    parts_.reported->evaluate(r.obs.q, reported_h_);
    r.reported_h = &reported_h_;
  }
  r.tracking = nullptr;
  if (tracking_) {
    // The monitor judges the acting filter's barriers; the reported ones when they are the same.
    const std::vector<double>* acting_h = &reported_h_;
    if (parts_.reported != parts_.filter) {
      parts_.filter->evaluate(r.obs.q, acting_h_);
      acting_h = &acting_h_;
    }
    if (tracking_->observe(r.obs.q, *acting_h, dt_s_)) {
      // The certificate failed on the arm: the monitor's stop takes over from the filter.
      u = tracking_->stop_command(dt_s_);
      r.status = StepStatus::kTrackingFault;
    }
    tracking_->sent(u, r.status == StepStatus::kCertified);
    r.tracking = &*tracking_;
  }
  r.u_sent = u;
  r.compute_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  r.late = r.compute_us > dt_s_ * 1e6;
  r.missed_deadline = r.tick_interval_s > kMissedDeadlinePeriods * dt_s_;
  compute_us_.push_back(r.compute_us);
  late_ += r.late;
  missed_ += r.missed_deadline;
  max_interval_s_ = std::max(max_interval_s_, r.tick_interval_s);

  for (StepObserver* o : observers_) o->on_step(r);
  parts_.backend->send_velocity(to_joints(u));
  u_prev_sent_ = u;
  if (op) op->outcome(r);
  parts_.backend->wait_for_tick();
  ++step_;
  return r;
}

LoopTiming ControlLoop::timing() const {
  LoopTiming t;
  t.control_period_s = dt_s_;
  t.steps = step_;
  t.late_steps = late_;
  t.missed_deadlines = missed_;
  t.compute_us_p50 = percentile(compute_us_, 0.5);
  t.compute_us_p99 = percentile(compute_us_, 0.99);
  t.compute_us_max = compute_us_.empty() ? 0.0 : *std::max_element(compute_us_.begin(), compute_us_.end());
  t.tick_interval_max_s = max_interval_s_;
  return t;
}

}  // namespace semsafe::loop
