#include "bench/runner/sim_session.h"

#include <stdexcept>
#include <utility>

#include "bench/runner/filter_session.h"
#include "core/key_check.h"
#include "filter/tracking_monitor.h"
#include "robot/backend_config.h"

namespace semsafe::runner {
namespace {

// Why the step's command was not sent as certified, one line ("" when it was).
std::string step_reason(const loop::StepRecord& r) {
  if (r.operator_stop) return r.stop_reason;
  if (r.status == loop::StepStatus::kTrackingFault && r.tracking)
    return filter::to_string(r.tracking->fault());
  if ((r.status == loop::StepStatus::kRelaxed || r.status == loop::StepStatus::kSafeStop) && r.filter_result)
    return r.filter_result->reason;
  return "";
}

}  // namespace

SimSetup sim_setup(const SimArguments& a) {
  SimSetup setup;
  EpisodeConfig& c = setup.config;
  if (!a.config_path.empty() && !a.config.is_null())
    throw robot::ConfigError("config: give a run configuration file or a configuration, not both");
  if (!a.config_path.empty()) apply_config_file(a.config_path, c);
  else if (!a.config.is_null()) {
    if (!a.config.is_object()) throw robot::ConfigError("config: must be a JSON object");
    if (const auto unknown = core::unknown_key_in(a.config, {"robot", "filter", "teleop", "episode", "pipeline"}))
      throw robot::ConfigError("config: " + *unknown);
    apply_config_json(a.config, "config", c);
  }
  if (a.scene.empty()) throw robot::ConfigError("scene: empty (a scene name or path)");
  if (a.held.empty()) throw robot::ConfigError("held: empty ('none' is the word for empty-handed)");
  c.scene = a.scene;
  c.held = a.held;
  c.filter = parse_filter_mode(a.filter);
  c.monitor = a.monitor;
  c.seed = a.seed;
  if (a.steps) {
    if (*a.steps < 1) throw robot::ConfigError("steps: must be at least 1");
    c.steps = *a.steps;
  }
  FilterSpec spec;   // the context argument means what it means for a SafetyFilter
  spec.pipeline = c.pipeline;
  apply_context_argument(a.context, spec);
  c.pipeline.context = spec.pipeline.context;
  setup.context = spec.context;
  setup.context_where = spec.context_where;
  setup.cases_dir = a.cases_dir;
  return setup;
}

SimSession::SimSession(SimSetup setup)
    : config_(std::move(setup.config)),
      cases_dir_(std::move(setup.cases_dir)),
      given_context_(std::move(setup.context)),
      context_where_(std::move(setup.context_where)) {
  config_.log_steps = false;           // no step log: the caller sees every step itself
  config_.log_angular_speed = false;
  config_.cases_dir = cases_dir_;
  build();
}

SimSession::~SimSession() = default;

void SimSession::build() {
  if (config_.robot.backend != "mujoco")
    throw robot::ConfigError("Sim: robot backend '" + config_.robot.backend + "': the Sim runs the simulated arm (mujoco) only");
  // Maps and synthesised contexts are files the case pipeline keeps; without a folder for them
  // nothing may be written anywhere.
  const bool writes = uses_scan(config_.pipeline) || (!given_context_ && config_.context_path.empty() &&
                                                      config_.pipeline.context == ContextSource::kSynthesised);
  if (writes && cases_dir_.empty())
    throw robot::ConfigError("cases_dir: this pipeline makes a map or a synthesised context and needs a folder to keep it in");
  loop_.reset();                       // it points into the world, the world into the inputs
  world_.reset();
  inputs_.reset();
  fresh_ = false;
  if (given_context_) {                // the caller's context, matched to this seed's layout
    FilterSpec spec;
    spec.held = config_.held;
    spec.pipeline = config_.pipeline;
    spec.cases_dir = cases_dir_;
    spec.cases_path = config_.cases_path;
    spec.context = given_context_;
    spec.context_where = context_where_;
    spec.surface_spacing_m = config_.surface_spacing_m;
    inputs_ = session_case_inputs(sim::load_scene(config_.scene, config_.seed), spec);
  }
  world_ = build_episode_world(config_, cases_dir_, inputs_ ? &*inputs_ : nullptr);
  if (!world_->checker) throw std::logic_error("Sim: the episode world has no ground truth");
  loop::LoopParts parts = world_->loop_parts(config_);
  parts.reported = nullptr;            // observe() evaluates the barriers at the state a step leads to
  loop_ = std::make_unique<loop::ControlLoop>(parts, loop_settings(config_));
  counts_ = ViolationCounts{};
  info_ = SimStepInfo{};
  observe();
  fresh_ = true;
}

const SimObservation& SimSession::reset(std::optional<std::uint64_t> seed) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool same_seed = !seed || *seed == config_.seed;
  if (fresh_ && same_seed) return obs_;   // a world just built is the one reset would build
  if (seed) config_.seed = *seed;
  build();
  return obs_;
}

const SimObservation& SimSession::step(const loop::Twist& twist) {
  if (!twist.linear.allFinite() || !twist.angular.allFinite())
    throw std::invalid_argument("twist: must be 6 finite numbers (linear m/s, angular rad/s)");
  return step_command(loop::Command::of_twist(twist));
}

const SimObservation& SimSession::step_joint_velocity(const filter::Vector7d& dq_rad_s) {
  if (!dq_rad_s.allFinite()) throw std::invalid_argument("dq: must be 7 finite numbers (rad/s)");
  return step_command(loop::Command::of_joint_velocity(dq_rad_s));
}

const SimObservation& SimSession::step_command(const loop::Command& command) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!loop_) throw std::logic_error("Sim: no episode (a failed reset); call reset()");
  if (loop_->steps_done() >= config_.steps)
    throw std::logic_error("Sim: the episode is over after " + std::to_string(config_.steps) + " steps; call reset()");
  const loop::StepRecord& r = loop_->step(command);
  info_.status = r.status;
  info_.reason = step_reason(r);
  info_.u_cmd = r.u_cmd;
  info_.u_sent = r.u_sent;
  info_.slack_sem = r.filter_result ? r.filter_result->slack_sem : 0.0;
  info_.slack_env = r.filter_result ? r.filter_result->slack_env : 0.0;
  info_.compute_us = r.compute_us;
  fresh_ = false;
  observe();
  counts_.add(obs_.violations);
  return obs_;
}

void SimSession::observe() {
  const loop::Observation o = loop_->observe();
  obs_.step = loop_->steps_done();
  obs_.t_s = o.t_s;
  obs_.q = o.q;
  obs_.dq = o.dq;
  obs_.tcp = o.tcp;
  obs_.tcp_quat = Eigen::Quaterniond(o.tcp_rotation);
  world_->semantic->evaluate(o.q, obs_.h);
  obs_.violations = world_->checker->check(o.q);
}

bool SimSession::done() const { return steps_done() >= config_.steps; }
int SimSession::steps_done() const { return loop_ ? loop_->steps_done() : 0; }
double SimSession::control_period_s() const { return loop_ ? loop_->control_period_s() : 0.0; }
const EpisodeWorld& SimSession::world() const {
  if (!world_) throw std::logic_error("Sim: no episode (a failed reset); call reset()");
  return *world_;
}
const std::vector<std::string>& SimSession::group_names() const { return world().semantic->group_names(); }
const sim::SceneDescription& SimSession::scene() const { return world().scene; }
const context::SemanticContext& SimSession::context() const { return world().inputs->context; }
const std::vector<std::string>& SimSession::warnings() const { return world().warnings; }
loop::LoopTiming SimSession::timing() const { return loop_ ? loop_->timing() : loop::LoopTiming{}; }

}  // namespace semsafe::runner
