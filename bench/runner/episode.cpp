#include "bench/runner/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <iterator>
#include <optional>
#include <string_view>
#include <vector>

#include "bench/runner/episode_log.h"
#include "bench/runner/ground_truth_context.h"
#include "bench/runner/ground_truth_objects.h"
#include "bench/runner/operator_factory.h"
#include "core/io.h"
#include "core/key_check.h"
#include "filter/safety_filter.h"
#include "filter/semantic_adapter.h"
#include "filter/tracking_monitor.h"
#include "robot/backend_config.h"
#include "robot/mujoco_backend.h"
#include "sim/sim_model.h"

namespace semsafe::runner {
namespace {

using filter::Vector7d;

Vector7d to_vec(const robot::Joints& a) { return Eigen::Map<const Vector7d>(a.data()); }
robot::Joints to_joints(const Vector7d& v) {
  robot::Joints a;
  for (int j = 0; j < 7; ++j) a[j] = v[j];
  return a;
}
std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// The held object as the filter sees it: each part's bounding box in the TCP frame.
filter::HeldObject filter_held_object(const sim::HeldObject& held) {
  std::vector<filter::HeldPartBox> boxes;
  for (const auto& p : held.parts) {
    filter::HeldPartBox b;
    b.center_tcp = p.pose.translation();
    b.rotation_tcp = p.pose.linear();
    b.half_extents = p.size;   // box/ellipsoid half-extents; cylinder (r, r, h/2); sphere (r, r, r)
    boxes.push_back(b);
  }
  return filter::make_held_object(held.name, boxes);
}

context::SemanticContext geometric_only(context::SemanticContext c) {
  c.unsafe_relations.clear();
  c.caution.clear();
  c.rotation = context::Rotation::kFree;
  return c;
}

double json_number(const nlohmann::json& j, const char* key, double fallback, const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number()) throw robot::ConfigError(where + ": '" + key + "' must be a number");
  return j[key].get<double>();
}

// A number in [lo, hi] (finite by construction), refused with the range in the message.
double json_number_in(const nlohmann::json& j, const char* key, double fallback, double lo, double hi,
                      const std::string& where) {
  const double v = json_number(j, key, fallback, where);
  if (!(v >= lo && v <= hi))
    throw robot::ConfigError(where + ": '" + key + "' must lie in [" + nlohmann::json(lo).dump() + ", " +
                             nlohmann::json(hi).dump() + "]");
  return v;
}

void check_keys(const nlohmann::json& j, const std::vector<std::string_view>& known, const std::string& where) {
  if (!j.is_object()) throw robot::ConfigError(where + ": must be a JSON object");
  if (const auto message = core::unknown_key_in(j, known)) throw robot::ConfigError(where + ": " + *message);
}

// Longest episode a configuration may ask for: 24 h at 45 Hz (Table III's are 10 min); more is a typo.
constexpr double kMaxSteps = 24 * 3600 * 45;

// A barrier that cannot be evaluated (NaN) counts as violated in the statistics, never as far away.
double nan_as_violated(double h) { return std::isnan(h) ? -std::numeric_limits<double>::infinity() : h; }

bool json_bool(const nlohmann::json& j, const char* key, bool fallback, const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_boolean()) throw robot::ConfigError(where + ": '" + key + "' must be true or false");
  return j[key].get<bool>();
}

void apply_episode_section(const nlohmann::json& e, const std::string& where, EpisodeConfig& c) {
  check_keys(e, {"steps", "operator", "adversarial_speed_m_s", "log_steps"}, where);
  const double steps = json_number(e, "steps", c.steps, where);
  if (steps < 1) throw robot::ConfigError(where + ": 'steps' must be at least 1");
  if (steps != std::floor(steps) || steps > kMaxSteps)
    throw robot::ConfigError(where + ": 'steps' must be a whole number of at most " + nlohmann::json(kMaxSteps).dump() +
                             " (24 h at 45 Hz)");
  c.steps = static_cast<int>(steps);
  if (e.contains("operator")) {
    if (!e["operator"].is_string()) throw robot::ConfigError(where + ": 'operator' must be a string");
    c.operator_kind = e["operator"].get<std::string>();
    // Which operators exist is the factory's to say when the episode starts; a name is short and printable.
    if (c.operator_kind.empty() || core::one_line(c.operator_kind, 64) != c.operator_kind)
      throw robot::ConfigError(where + ": 'operator' must be 1 to 64 printable characters");
  }
  // Up to the FR3's 3 m/s Cartesian speed limit (the filter scales what it passes on anyway).
  c.adversarial_speed_m_s = json_number_in(e, "adversarial_speed_m_s", c.adversarial_speed_m_s, 0.0, 3.0, where);
  c.log_steps = json_bool(e, "log_steps", c.log_steps, where);
}

// One header line and one value line of the summary's scalar figures, for spreadsheets.
std::string summary_csv(const nlohmann::json& s) {
  auto field = [](const nlohmann::json& v) -> std::string {
    if (v.is_null()) return "";
    if (v.is_string()) {
      std::string q = "\"";
      for (char c : v.get<std::string>()) q += c == '"' ? std::string("\"\"") : std::string(1, c);
      return q + "\"";
    }
    return v.dump();
  };
  const nlohmann::json& v = s["violations"];   // null without ground truth
  auto pct = [&](const char* key) { return v.is_null() ? nlohmann::json() : v[key]; };
  const std::pair<const char*, nlohmann::json> columns[] = {
      {"scene", s["scene"]}, {"held", s["held"]}, {"filter", s["filter"]}, {"monitor", s["monitor"]},
      {"seed", s["seed"]}, {"steps", s["steps"]}, {"violation_pct", pct("any_pct")},
      {"violation_sem_pct", pct("sem_pct")}, {"violation_env_pct", pct("env_pct")},
      {"violation_self_pct", pct("self_pct")}, {"violation_lim_pct", pct("lim_pct")},
      {"task_completion", s["task_completion"]}, {"time_to_goal_s", s["time_to_goal_s"]},
      {"deviation_mean", s["deviation_mean"]}, {"relaxed_steps", s["relaxed_steps"]}, {"safe_stops", s["safe_stops"]},
      {"filter_step_us_p50", s["filter_step_us"]["p50"]}, {"filter_step_us_p99", s["filter_step_us"]["p99"]}};
  std::string header, values;
  for (std::size_t i = 0; i < std::size(columns); ++i) {
    if (i > 0) {
      header += ',';
      values += ',';
    }
    header += columns[i].first;
    values += field(columns[i].second);
  }
  return header + "\n" + values + "\n";
}

// The filter's barriers that are negative at q, as {"barrier": name, "h": value}, most negative first.
nlohmann::json barriers_below_zero(const filter::SafetyFilter& f, const Vector7d& q) {
  std::vector<double> h;
  f.evaluate(q, h);
  std::vector<std::pair<double, std::string>> below;
  for (size_t g = 0; g < h.size(); ++g)
    if (!(h[g] >= 0.0)) below.emplace_back(h[g], f.group_names()[g]);
  std::sort(below.begin(), below.end());
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [value, name] : below) out.push_back({{"barrier", name}, {"h", nan_as_violated(value)}});
  return out;
}

// Smallest semantic or environment h in group_h (the barriers the audit found going negative).
double min_sem_env(const filter::SafetyFilter& f, const std::vector<double>& group_h) {
  double m = std::numeric_limits<double>::infinity();
  for (size_t g = 0; g < group_h.size(); ++g) {
    const std::string& n = f.group_names()[g];
    if (n.rfind("h_sem_", 0) == 0 || n.rfind("h_env_", 0) == 0) m = std::min(m, nan_as_violated(group_h[g]));
  }
  return m;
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

const char* to_string(FilterMode m) {
  switch (m) {
    case FilterMode::kNone: return "none";
    case FilterMode::kGeometric: return "geometric";
    case FilterMode::kSemantic: return "semantic";
  }
  return "none";
}

FilterMode parse_filter_mode(const std::string& s) {
  if (s == "none") return FilterMode::kNone;
  if (s == "geometric" || s == "nominal") return FilterMode::kGeometric;
  if (s == "semantic") return FilterMode::kSemantic;
  throw robot::ConfigError("unknown filter '" + s + "' (none, geometric, semantic)");
}

nlohmann::json read_config_json(const std::string& path) {
  try {
    nlohmann::json j = core::parse_json_strict(core::read_text_file(path));
    if (core::json_depth(j) > core::kMaxJsonDepth)
      throw robot::ConfigError(path + ": nested more than " + std::to_string(core::kMaxJsonDepth) + " levels deep");
    return j;
  } catch (const nlohmann::json::exception& e) {   // parse_error, and out_of_range for 1e999
    throw robot::ConfigError(path + ": not valid JSON (" + core::one_line(e.what(), 200) + ")");
  } catch (const core::IoError& e) {
    throw robot::ConfigError(e.what());
  } catch (const core::DuplicateKeyError& e) {
    throw robot::ConfigError(path + ": " + e.what());
  }
}

void apply_config_file(const std::string& path, EpisodeConfig& c) {
  const nlohmann::json j = read_config_json(path);
  if (!j.is_object()) throw robot::ConfigError(path + ": must be a JSON object");
  check_keys(j, {"robot", "filter", "teleop", "episode", "pipeline"}, path);
  apply_config_json(j, path, c);
}

void apply_config_json(const nlohmann::json& j, const std::string& path, EpisodeConfig& c) {
  if (j.contains("robot")) c.robot = robot::parse_backend_config(j["robot"], path + ": robot");
  if (j.contains("filter")) {
    try {
      c.filter_settings = filter::filter_settings_from_json(j["filter"]);
    } catch (const filter::SettingsError& e) {
      throw robot::ConfigError(path + ": filter: " + e.what());
    }
  }
  if (j.contains("teleop")) {
    const auto& t = j["teleop"];
    const std::string where = path + ": teleop";
    check_keys(t, {"max_speed_m_s", "lowpass_tau_s", "noise_m_s", "rotation_rate_rad_s"}, where);
    // An operator's hand: at most the FR3's 3 m/s Cartesian limit (fr3_facts §2.3), a smoothing of at most 10 s,
    // noise up to 1 m/s and wrist rotation up to the FR3's 2.5 rad/s; none of them negative.
    c.teleop.max_speed_m_s = json_number_in(t, "max_speed_m_s", c.teleop.max_speed_m_s, 0.0, 3.0, where);
    if (!(c.teleop.max_speed_m_s > 0)) throw robot::ConfigError(where + ": 'max_speed_m_s' must be positive");
    c.teleop.lowpass_tau_s = json_number_in(t, "lowpass_tau_s", c.teleop.lowpass_tau_s, 0.0, 10.0, where);
    c.teleop.noise_m_s = json_number_in(t, "noise_m_s", c.teleop.noise_m_s, 0.0, 1.0, where);
    c.teleop.rotation_rate_rad_s = json_number_in(t, "rotation_rate_rad_s", c.teleop.rotation_rate_rad_s, 0.0, 2.5, where);
  }
  if (j.contains("episode")) apply_episode_section(j["episode"], path + ": episode", c);
  if (j.contains("pipeline")) c.pipeline = parse_pipeline_settings(j["pipeline"], path + ": pipeline");
}

nlohmann::json to_json(const EpisodeConfig& c) {
  return {{"scene", c.scene}, {"seed", c.seed}, {"held", c.held}, {"filter", to_string(c.filter)},
          {"monitor", c.monitor}, {"steps", c.steps}, {"operator", c.operator_kind}, {"context_path", c.context_path},
          {"robot", {{"backend", c.robot.backend}, {"control_rate_hz", c.robot.control_rate_hz},
                     {"physics_rate_hz", c.robot.physics_rate_hz}, {"initial_pose", c.robot.initial_pose}}},
          {"filter_settings", filter::to_json(c.filter_settings)}, {"pipeline", to_json(c.pipeline)},
          {"teleop", {{"max_speed_m_s", c.teleop.max_speed_m_s}, {"lowpass_tau_s", c.teleop.lowpass_tau_s},
                      {"noise_m_s", c.teleop.noise_m_s}, {"rotation_rate_rad_s", c.teleop.rotation_rate_rad_s}}}};
}

CaseSource case_source(const EpisodeConfig& config, const std::string& out_dir) {
  CaseSource c;
  c.held = config.held;
  c.pipeline = config.pipeline;
  c.cases_dir = config.cases_dir.empty() ? out_dir + "/case" : config.cases_dir;
  c.cases_path = config.cases_path.empty() ? default_cases_path() : config.cases_path;
  c.surface_spacing_m = config.surface_spacing_m;
  c.context_path = config.context_path;
  return c;
}

EpisodeSummary run_episode(const EpisodeConfig& config, const std::string& out_dir, const CaseInputs* shared) {
  // Scene, model, envelopes and context: everything that can fail on bad input comes first.
  const auto scene = sim::load_scene(config.scene, config.seed);
  const auto held = sim::load_held_object(config.held);
  const auto sim_model = sim::SimModel::build(scene, held);
  const CaseSource source = case_source(config, out_dir);
  std::optional<CaseInputs> own;
  if (!shared) own = prepare_case_inputs(scene, source);
  const CaseInputs& inputs = shared ? *shared : *own;
  const auto& context = inputs.context;
  const auto& env = inputs.envelopes;
  std::vector<std::string> warnings = inputs.warnings;
  // Ground truth exists only in simulation: on the real arm the scene description is what the
  // user described, and its labels need not be in the labelled dataset.
  const bool simulated = config.robot.backend == "mujoco";
  const auto truth =
      simulated ? ground_truth_context(source.cases_path, config.held, scene.labels()) : context::SemanticContext{};
  std::optional<GroundTruthChecker> checker;
  if (simulated) checker.emplace(scene, held, truth, config.violations);

  // The configured backend: the simulated arm, or the real FR3 with the same filter and context.
  const std::unique_ptr<robot::RobotBackend> backend = robot::make_backend(config.robot, sim_model.get());
  // The simulated servos' per-tick diagnostics go only into the step log ("servo").
  if (auto* mj = dynamic_cast<robot::MujocoBackend*>(backend.get())) mj->set_tick_diagnostics(config.log_steps);
  const double dt = backend->control_period_s();
  filter::FilterSettings settings = config.filter_settings;
  settings.dt_s = dt;
  const auto held_for_filter = filter_held_object(held);
  // The semantic filter always runs to report every barrier; it acts only in semantic mode.
  filter::SafetyFilter semantic(settings, filter::make_filter_scene(env, context, settings, held_for_filter));
  std::optional<filter::SafetyFilter> geometric;   // the nominal filter, built only when it acts
  if (config.filter == FilterMode::kGeometric) {
    envelopes::Envelopes geometric_env = env;
    geometric_env.semantic.clear();
    geometric.emplace(settings,
                      filter::make_filter_scene(geometric_env, geometric_only(context), settings, held_for_filter));
  }
  filter::SafetyFilter& acting = geometric ? *geometric : semantic;
  const bool filtering = config.filter != FilterMode::kNone && !config.monitor;

  filter::DiffIk ik(config.ik);
  filter::Fr3Kinematics kin;
  const Vector7d q0 = to_vec(backend->read_state().q);
  kin.update(q0);
  // Forward invariance needs a safe start: a layout that starts inside a true unsafe region would
  // count the escape as the filter's violation. Reported, not hidden.
  const std::vector<std::string> start_violates = checker ? checker->check(q0).kinds() : std::vector<std::string>{};
  if (!start_violates.empty())
    warnings.push_back("the episode starts in violation (" + nlohmann::json(start_violates).dump() + ")");
  // Invariance holds only from inside the safe set: a start inside the filter's own (margin-grown)
  // envelopes is not a violation of the truth, but the filter must first push out of it. Reported.
  const nlohmann::json start_inside = barriers_below_zero(semantic, q0);
  if (!start_inside.empty())
    warnings.push_back("the episode starts inside the filter's own envelopes (h < 0): " + start_inside.dump());
  semantic.capture_desired_rotation(q0);
  if (geometric) geometric->capture_desired_rotation(q0);
  const OperatorSpec operator_spec{config.operator_kind, config.teleop, config.adversarial_speed_m_s};
  const std::unique_ptr<Operator> teleop =
      make_operator(operator_spec, scene, kin.origin(filter::kFrameTcp), config.seed);

  core::make_directories(out_dir);
  std::unique_ptr<EpisodeLog> log;
  if (config.log_steps) log = std::make_unique<EpisodeLog>(out_dir + "/steps.jsonl");
  BarrierStats stats;
  ViolationCounts violations;
  double time_to_goal_s = -1.0;
  std::vector<double> solve_us, step_us, deviation, angular_speed;
  auto result = acting.make_result();
  std::vector<double> group_h;
  int relaxed = 0, stops = 0;
  Eigen::Matrix3d R_prev = kin.rotation(filter::kFrameTcp);
  // Tracking diagnostics (logged): the previous step's certified command, and the smallest
  // sem/env h it would have produced with perfect tracking (the barriers evaluated at q + u dt).
  Vector7d u_cert_prev = Vector7d::Zero();
  double h_ideal_next = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> group_h_ideal;
  // The tracking monitor (filter/tracking_monitor.h) guards every filtered run: it latches on the
  // first departure and the loop then decelerates to a stop and stays stopped.
  std::optional<filter::TrackingMonitor> tracker;
  if (filtering) tracker.emplace();
  std::vector<double> acting_h;
  int tracking_fault_steps = 0;
  double tracking_fault_t = 0.0;

  for (int step = 0; step < config.steps; ++step) {
    const auto state = backend->read_state();
    const Vector7d q = to_vec(state.q);
    kin.update(q);
    const Eigen::Vector3d tcp = kin.origin(filter::kFrameTcp);
    const Twist twist = teleop->command(tcp, dt);
    filter::Vector6d xdot;
    xdot << twist.linear, twist.angular;
    const Vector7d u_cmd = ik.solve(q, xdot);

    Vector7d u_cert = u_cmd;
    if (config.filter != FilterMode::kNone) {
      acting.certify(q, u_cmd, result);
      if (filtering) u_cert = result.u_cert;
      relaxed += result.status == filter::FilterStatus::kRelaxed;
      stops += result.status == filter::FilterStatus::kSafeStop;
      solve_us.push_back(result.solve_us);
      step_us.push_back(result.step_us);
    }
    semantic.evaluate(q, group_h);
    bool tracking_fault = false;
    if (tracker) {
      if (geometric) geometric->evaluate(q, acting_h);
      if (tracker->observe(q, geometric ? acting_h : group_h, dt)) {
        if (tracking_fault_steps == 0) tracking_fault_t = state.time_s;
        u_cert = tracker->stop_command(dt);
        tracking_fault = true;
        ++tracking_fault_steps;
      }
      tracker->sent(u_cert, !tracking_fault && result.status == filter::FilterStatus::kCertified);
    }

    const Eigen::Matrix3d R = kin.rotation(filter::kFrameTcp);
    const double omega = Eigen::AngleAxisd(R * R_prev.transpose()).angle() / dt;
    R_prev = R;
    if (step > 0) angular_speed.push_back(omega);
    deviation.push_back((u_cert - u_cmd).norm());
    const StepViolations violated = checker ? checker->check(q) : StepViolations{};
    violations.add(violated);
    if (time_to_goal_s < 0 && teleop->finished()) time_to_goal_s = state.time_s;
    for (size_t g = 0; g < semantic.group_names().size(); ++g)
      stats.add(semantic.group_names()[g], nan_as_violated(group_h[g]));
    if (!log) {
      backend->send_velocity(to_joints(u_cert));
      backend->wait_for_tick();
      continue;
    }

    nlohmann::json row;
    row["t"] = state.time_s;
    row["q"] = to_std(q);
    row["tcp"] = {tcp.x(), tcp.y(), tcp.z()};
    const Eigen::Quaterniond quat(R);
    row["tcp_quat"] = {quat.w(), quat.x(), quat.y(), quat.z()};
    row["tcp_angular_speed"] = omega;
    row["u_cmd"] = to_std(u_cmd);
    row["u_cert"] = to_std(u_cert);
    row["dq"] = to_std(to_vec(state.dq));
    // Every row has the same fields (null before the first tick).
    row["track_err_inf"] = step > 0 ? nlohmann::json((to_vec(state.dq) - u_cert_prev).lpNorm<Eigen::Infinity>()) : nullptr;
    row["h_ideal_err"] = step > 0 ? nlohmann::json(min_sem_env(semantic, group_h) - h_ideal_next) : nullptr;
    row["servo"] = servo_diagnostics(*backend);
    semantic.evaluate(q + u_cert * dt, group_h_ideal);
    h_ideal_next = min_sem_env(semantic, group_h_ideal);
    u_cert_prev = u_cert;
    if (config.filter != FilterMode::kNone) {
      row["status"] = tracking_fault ? "tracking_fault" : filter::to_string(result.status);
      if (tracking_fault) row["reason"] = filter::to_string(tracker->fault());
      else if (result.status != filter::FilterStatus::kCertified) row["reason"] = result.reason;
      if (tracker)
        row["track_mean_err"] = std::isnan(tracker->last_velocity_error()) ? nlohmann::json(nullptr)
                                                                           : nlohmann::json(tracker->last_velocity_error());
      row["u_filter"] = to_std(result.u_cert);
      row["slack_sem"] = result.slack_sem;
      row["slack_env"] = result.slack_env;
      row["solve_us"] = result.solve_us;
      row["candidates"] = result.num_candidates;
      nlohmann::json active = nlohmann::json::array();
      for (const auto& r : result.rows)
        if (r.active) active.push_back(*r.name);
      row["active"] = active;
    }
    for (size_t g = 0; g < semantic.group_names().size(); ++g) row[semantic.group_names()[g]] = group_h[g];
    if (checker) row["violates"] = violated.kinds();
    if (step == 0 && !warnings.empty()) row["warnings"] = warnings;   // the log says what the summary says
    log->write(row);

    backend->send_velocity(to_joints(u_cert));
    backend->wait_for_tick();
  }
  if (log) log->finish();
  if (config.log_angular_speed)
    core::write_file_atomic(out_dir + "/angular_speed.json", nlohmann::json(angular_speed).dump() + "\n");

  nlohmann::json pipeline_used = to_json(config.pipeline);
  if (!config.context_path.empty()) pipeline_used["context"] = "file " + config.context_path;
  nlohmann::json fault_json = nullptr;
  if (tracker && tracker->tripped()) {
    fault_json = {{"step", tracker->fault_step()}, {"t", tracking_fault_t}, {"kind", filter::to_string(tracker->fault())},
                  {"value", tracker->fault_value()}};
    if (tracker->fault_joint() >= 0) fault_json["joint"] = tracker->fault_joint() + 1;
    if (tracker->fault_group() >= 0) fault_json["barrier"] = acting.group_names()[tracker->fault_group()];
    warnings.push_back("tracking fault at step " + std::to_string(tracker->fault_step()) + " (" +
                       filter::to_string(tracker->fault()) + "): the arm did not do what the filter certified; "
                       "stopped for the rest of the episode");
  }
  EpisodeSummary s;
  s.relaxed_steps = relaxed;
  s.safe_stops = stops;
  s.violations = violations;
  double deviation_mean = 0.0;
  for (double d : deviation) deviation_mean += d / static_cast<double>(deviation.size());
  s.min_h_sem = stats.min_with_prefix("h_sem_");
  s.min_h_env = stats.min_with_prefix("h_env_");
  s.min_h_self = stats.min_with_prefix("h_self_");
  s.min_h_lim = stats.min_with_prefix("h_lim_");
  // null: the kind never came near (+inf); "nan": some barrier could not be evaluated (violated).
  auto json_min = [](double v) {
    if (std::isfinite(v)) return nlohmann::json(v);
    return v < 0 ? nlohmann::json("nan") : nlohmann::json(nullptr);
  };
  nlohmann::json minima;
  for (const auto& [name, h] : stats.minima()) minima[name] = json_min(h);
  s.json = {{"scene", scene.name}, {"seed", config.seed}, {"held", config.held},
            {"filter", to_string(config.filter)}, {"monitor", config.monitor},
            {"model", sim_model->identity()}, {"backend", backend->name()}, {"steps", config.steps},
            {"control_period_s", dt},
            {"operator", config.operator_kind},
            {"waypoints", teleop->waypoints_total()}, {"waypoints_reached", teleop->waypoints_reached()},
            {"relaxed_steps", relaxed}, {"safe_stops", stops},
            {"tracking_faults", tracking_fault_steps}, {"tracking_fault", fault_json},
            {"violations", checker ? violations.to_json() : nlohmann::json(nullptr)},   // null: no ground truth
            {"task_completion", teleop->waypoints_total() > 0 ? static_cast<double>(teleop->waypoints_reached()) /
                                                                    static_cast<double>(teleop->waypoints_total())
                                                              : 0.0},
            {"time_to_goal_s", time_to_goal_s >= 0 ? nlohmann::json(time_to_goal_s) : nlohmann::json(nullptr)},
            {"deviation_mean", deviation_mean},
            {"min_h", {{"sem", json_min(s.min_h_sem)}, {"env", json_min(s.min_h_env)},
                       {"self", json_min(s.min_h_self)}, {"lim", json_min(s.min_h_lim)}}},
            {"min_h_by_barrier", minima},
            {"solve_us", to_json(percentiles(solve_us))}, {"filter_step_us", to_json(percentiles(step_us))},
            {"deviation_norm", to_json(percentiles(deviation))},
            {"tcp_angular_speed", to_json(percentiles(angular_speed))},
            {"num_semantic_envelopes", env.semantic.size()}, {"num_environment_envelopes", env.environment.size()},
            {"pipeline", pipeline_used}, {"start_violates", start_violates}, {"start_inside_envelopes", start_inside},
            {"context_defaults", inputs.context_defaults}, {"warnings", warnings},
            // the context's conservative fallback decisions, by cause (llm/context/semantic_context.h)
            {"context_fallbacks", context::fallback_summary(context)}};
  core::write_file_atomic(out_dir + "/summary.csv", summary_csv(s.json));
  core::write_file_atomic(out_dir + "/context.json", context::to_json(context).dump(2) + "\n");
  core::write_file_atomic(out_dir + "/config.json", to_json(config).dump(2) + "\n");
  core::write_file_atomic(out_dir + "/summary.json", s.json.dump(2) + "\n");
  return s;
}

}  // namespace semsafe::runner
