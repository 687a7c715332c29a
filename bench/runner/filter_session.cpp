#include "bench/runner/filter_session.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "bench/runner/episode_world.h"
#include "bench/runner/ground_truth_context.h"
#include "core/io.h"
#include "core/key_check.h"
#include "filter/semantic_adapter.h"
#include "llm/synth/evaluation.h"
#include "llm/synth/llm_config.h"
#include "robot/backend_config.h"
#include "sim/held_object.h"
#include "sim/scene.h"

namespace semsafe::runner {
namespace {

llm::LlmConfig llm_config_of(const SynthesisSpec& spec) {
  if (!spec.config_path.empty() && !spec.config.is_null())
    throw std::invalid_argument("synthesize: give an LLM configuration file or a configuration, not both");
  llm::LlmConfig c;
  if (!spec.config_path.empty()) c = llm::load_llm_config(spec.config_path);
  else if (!spec.config.is_null()) c = llm::llm_config_from_json(spec.config, "synthesize: config");
  llm::LlmOverrides o;
  o.backend = spec.backend;
  o.strategy = spec.strategy;
  o.cache_mode = spec.cache_mode;
  o.cache_dir = spec.cache_dir;
  o.votes = spec.votes;
  return llm::apply(c, o);
}

void check_finite(const filter::Vector7d& v, const char* what) {
  if (!v.allFinite()) throw std::invalid_argument(std::string(what) + ": must be 7 finite numbers");
}

std::vector<std::string> labels_of(const std::vector<envelopes::ObjectPoints>& objects) {
  std::vector<std::string> labels;
  for (const auto& o : objects)
    if (std::find(labels.begin(), labels.end(), o.label) == labels.end()) labels.push_back(o.label);
  return labels;
}

// The context of the filter: the caller's, or the pipeline's (the labelled dataset's, or
// synthesised in memory from the objects' labels: a library call writes no files of its own).
context::SemanticContext filter_context(const FilterSpec& spec, const sim::SceneDescription& scene,
                                        const std::vector<envelopes::ObjectPoints>& objects) {
  if (spec.context) return *spec.context;
  const std::vector<std::string> labels = labels_of(objects);
  if (spec.pipeline.context == ContextSource::kGroundTruth)
    return ground_truth_context(spec.cases_path.empty() ? default_cases_path() : spec.cases_path, spec.held, labels);
  SynthesisSpec s;
  s.held = spec.held;
  s.labels = labels;
  s.scene_description = scene.description;
  s.config = spec.pipeline.llm;
  // As the case pipeline: fallback decisions are kept (conservative) and warned about, not refused.
  s.allow_fallback = true;
  return context::context_from_json(synthesize_context(s));
}

constexpr const char* kJsonTextWhere = "context (JSON text)";

bool is_json_text(const std::string& s) {
  const auto first = std::find_if(s.begin(), s.end(), [](unsigned char c) { return !std::isspace(c); });
  return first != s.end() && *first == '{';
}

}  // namespace

nlohmann::json synthesize_context(const SynthesisSpec& spec) {
  if (spec.held.empty()) throw std::invalid_argument("held: empty ('none' is the word for empty-handed)");
  const llm::SynthesisResult r =
      llm::synth_context(llm_config_of(spec), {spec.held, spec.labels, spec.scene_description});
  if (!spec.allow_fallback && r.stats.queries > 0 && r.stats.fallback_decisions >= r.stats.queries)
    throw std::runtime_error("synthesize: every one of " + std::to_string(r.stats.queries) +
                             " decisions is a conservative fallback: no request got a usable answer from the model "
                             "(allow_fallback accepts the fallback context)");
  return context::to_json(r.context);
}

context::SemanticContext parse_context_argument(const std::string& path_or_json) {
  if (!is_json_text(path_or_json)) return context::load_context(path_or_json);
  const std::string where = kJsonTextWhere;
  nlohmann::json j;
  try {
    j = core::parse_json_strict(path_or_json);
  } catch (const std::exception& e) {   // parse errors, 1e999, a key written twice
    throw context::ContextError(where + ": not valid JSON (" + core::one_line(e.what(), 200) + ")");
  }
  if (core::json_depth(j) > core::kMaxJsonDepth)
    throw context::ContextError(where + ": nested more than " + std::to_string(core::kMaxJsonDepth) + " levels deep");
  try {
    return context::context_from_json(j);
  } catch (const context::ContextError& e) {
    throw context::ContextError(where + ": " + e.what());
  }
}

void apply_context_argument(const std::string& argument, FilterSpec& spec) {
  if (argument.empty()) return;
  if (argument == "ground_truth") {
    spec.pipeline.context = ContextSource::kGroundTruth;
  } else if (argument == "synthesised" || argument == "synthesized") {
    spec.pipeline.context = ContextSource::kSynthesised;
  } else {
    spec.context = parse_context_argument(argument);
    spec.context_where = is_json_text(argument) ? kJsonTextWhere : argument;
  }
}

CaseInputs session_case_inputs(const sim::SceneDescription& scene, const FilterSpec& spec) {
  if (uses_scan(spec.pipeline) && spec.cases_dir.empty())
    throw robot::ConfigError("cases_dir: perceived envelopes need a folder to keep the scan's map in");
  CaseInputs in;
  const auto objects = case_objects(scene, spec.pipeline, spec.cases_dir, spec.surface_spacing_m, &in.warnings);
  in.context = filter_context(spec, scene, objects);
  for (const auto& w : in.context.warnings) in.warnings.push_back("context: " + w);
  const std::string where = spec.context ? spec.context_where : "context";
  try {
    match_case_context(spec.held, objects, where, in);
  } catch (const std::runtime_error& e) {   // a context for another held object or scene: bad input
    throw context::ContextError(e.what());
  }
  in.envelopes = fit_case_envelopes(scene, objects, in.context, spec.pipeline);
  return in;
}

FilterSession::FilterSession(const FilterSpec& spec) {
  // Everything that reads a file or a value comes first, each naming what it read.
  const filter::FilterSettings settings = filter::filter_settings_from_json(spec.filter);   // "filter settings: ..."
  const bool from_map = spec.pipeline.envelopes == EnvelopeSource::kMap;
  if (spec.scene.empty() && !from_map)
    throw robot::ConfigError("scene: empty (a scene name or path; only envelopes from a map folder need none)");
  sim::SceneDescription scene;
  if (!spec.scene.empty()) scene = sim::load_scene(spec.scene, spec.seed);
  else scene.name = "map";
  const sim::HeldObject held = sim::load_held_object(spec.held);

  CaseInputs in = session_case_inputs(scene, spec);
  context_ = std::move(in.context);
  warnings_ = std::move(in.warnings);
  semantic_envelopes_ = static_cast<int>(in.envelopes.semantic.size());
  environment_envelopes_ = static_cast<int>(in.envelopes.environment.size());
  filter_ = std::make_unique<filter::SafetyFilter>(
      settings, filter::make_filter_scene(in.envelopes, context_, settings, filter_held_object(held)));
  result_ = filter_->make_result();
}

FilterSession::~FilterSession() = default;

Certification FilterSession::certify(const filter::Vector7d& q, const filter::Vector7d& u_cmd) {
  check_finite(q, "q");
  check_finite(u_cmd, "u_cmd");
  std::lock_guard<std::mutex> lock(mutex_);
  filter_->certify(q, u_cmd, result_);
  Certification c;
  c.u_cert = result_.u_cert;
  c.status = result_.status;
  c.reason = result_.reason;
  c.slack_sem = result_.slack_sem;
  c.slack_env = result_.slack_env;
  c.group_h = result_.group_h;
  c.active_rows = result_.num_active;
  c.candidate_rows = result_.num_candidates;
  c.solve_us = result_.solve_us;
  c.step_us = result_.step_us;
  return c;
}

std::vector<double> FilterSession::evaluate(const filter::Vector7d& q) const {
  check_finite(q, "q");
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<double> h;
  filter_->evaluate(q, h);
  return h;
}

void FilterSession::reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  filter_->reset();
}

const std::vector<std::string>& FilterSession::group_names() const { return filter_->group_names(); }
int FilterSession::relaxed_steps() const { return filter_->relaxed_steps(); }
int FilterSession::safe_stops() const { return filter_->safe_stops(); }
const filter::FilterSettings& FilterSession::settings() const { return filter_->settings(); }

}  // namespace semsafe::runner
