// The semantic safety filter as an object a program outside the episode runner can hold (the
// Python bindings in src/python, a user's own controller): made from a scene or a map folder, a
// semantic context and filter settings the way an episode makes its semantic filter (scene ->
// object points -> context matched to them -> envelopes -> filter scene), then asked to certify one
// command at a time. And constraint synthesis as `semsafe synth` does it, returning the context.
// Every failure is a one-line exception naming the input (robot::ConfigError, sim::SceneError,
// context::ContextError, filter::SettingsError, std::invalid_argument for a bad array value).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bench/runner/case_pipeline.h"
#include "filter/safety_filter.h"
#include "llm/context/semantic_context.h"

namespace semsafe::runner {

// `semsafe synth`: which model answers and how (the CLI's flags; unset ones keep the file's value).
struct SynthesisSpec {
  std::string held;                      // "none" for empty-handed; empty is an error
  std::vector<std::string> labels;       // scene labels
  std::string scene_description;
  std::string config_path;               // LLM configuration file (--config); "" for the defaults
  nlohmann::json config = nullptr;       // or the same as JSON (null: none); not both
  std::optional<std::string> backend, strategy, cache_mode, cache_dir;
  std::optional<int> votes;
  // A context whose every decision is the conservative fallback means the model answered nothing
  // usable; it is an error unless accepted (the CLI's --allow-fallback).
  bool allow_fallback = false;
};

// The synthesised context (context::to_json form). Throws one-line errors.
nlohmann::json synthesize_context(const SynthesisSpec& spec);

// A context given by the caller: a file path, or JSON text (anything whose first non-blank
// character is '{'). Throws context::ContextError naming the file, or "context (JSON text)".
context::SemanticContext parse_context_argument(const std::string& path_or_json);

struct FilterSpec {
  // Scene name (scenes/<name>.json) or path. May be empty when envelopes come from a map folder:
  // the default workspace is then used and no scene description goes to synthesis.
  std::string scene = "laptop_books";
  std::uint64_t seed = 0;                // the scene's layout (0: nominal)
  std::string held = "cup of water";
  // Envelopes: ground_truth (the scene's primitives), perception (render, map, fit; the map is kept
  // in cases_dir) or map (pipeline.map_dir). Context: ground_truth (the labelled dataset) or
  // synthesised (pipeline.llm, in memory), unless `context` is given.
  PipelineSettings pipeline;
  std::string cases_dir;                 // perception only: where the scan's map is made and reused
  std::string cases_path;                // labelled dataset; "" = llm/data/constraints.jsonl
  std::optional<context::SemanticContext> context;   // the caller's context in place of the pipeline's
  std::string context_where = "context";             // names the caller's context in messages
  nlohmann::json filter = nlohmann::json::object();  // a run configuration's "filter" section
  double surface_spacing_m = 0.01;       // ground-truth point density
};

// What certify() says about one command.
struct Certification {
  filter::Vector7d u_cert = filter::Vector7d::Zero();
  filter::FilterStatus status = filter::FilterStatus::kSafeStop;
  std::string reason;                    // empty when certified
  double slack_sem = 0, slack_env = 0;
  std::vector<double> group_h;           // per group_names(); +inf: too far to give a row this step
  int active_rows = 0, candidate_rows = 0;
  double solve_us = 0, step_us = 0;      // the filter's own timing of this call
};

// A case's inputs (case_pipeline.h) for spec's held object, pipeline and context, made in memory:
// the objects of the pipeline's envelope source, the given context (or the pipeline's: the labelled
// dataset's, or synthesised in memory, never written), matched to the objects
// (match_context_to_episode; a context for another held object or scene is a ContextError), and
// the envelopes fitted for it. Only a perceived map is written (to spec.cases_dir). spec's scene,
// seed and filter are not read: `scene` is the loaded scene.
CaseInputs session_case_inputs(const sim::SceneDescription& scene, const FilterSpec& spec);

// An outside caller's context argument into spec: "" keeps the pipeline's source; "ground_truth"
// or "synthesised" choose that source; anything else is a path or JSON text (parse_context_argument).
void apply_context_argument(const std::string& argument, FilterSpec& spec);

class FilterSession {
 public:
  explicit FilterSession(const FilterSpec& spec);
  ~FilterSession();

  // Certifies u_cmd (rad/s) at q (rad). Throws std::invalid_argument for a non-finite q or u_cmd
  // (nothing is certified; the filter's state is unchanged). Calls are serialised.
  Certification certify(const filter::Vector7d& q, const filter::Vector7d& u_cmd);
  // Exact smallest h of every group at q, without pruning. Throws as certify for a non-finite q.
  std::vector<double> evaluate(const filter::Vector7d& q) const;
  // Forget the previous command (the safe stop's reference) and the QP warm start.
  void reset();

  const std::vector<std::string>& group_names() const;
  const context::SemanticContext& context() const { return context_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  int semantic_envelopes() const { return semantic_envelopes_; }
  int environment_envelopes() const { return environment_envelopes_; }
  int relaxed_steps() const;
  int safe_stops() const;
  const filter::FilterSettings& settings() const;

 private:
  context::SemanticContext context_;
  std::vector<std::string> warnings_;
  int semantic_envelopes_ = 0, environment_envelopes_ = 0;
  std::unique_ptr<filter::SafetyFilter> filter_;
  filter::FilterResult result_;
  mutable std::mutex mutex_;
};

}  // namespace semsafe::runner
