// The inputs of a case's episodes, made with no hand-made files: the scene's scan is rendered
// (noise on), fused into a semantic object map, and the semantic context is synthesised from the
// map's labels and the held object (offline reasoner by default, any LLM backend by
// configuration). The ground-truth path (the scene description's own geometry and the labelled
// dataset's context) stays available for tests and as a reference.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "envelopes/build_envelopes.h"
#include "llm/context/semantic_context.h"
#include "sim/scene.h"

namespace semsafe::runner {

enum class EnvelopeSource {
  kGroundTruth,   // sampled surfaces of the scene description's primitives
  kPerception,    // render the scan, build the map, fit superquadrics (the paper's pipeline)
  kMap,           // a map saved by `semsafe map` (e.g. of a real recording): PipelineSettings::map_dir
};
enum class ContextSource {
  kGroundTruth,   // the repository's labelled dataset (llm/data/constraints.jsonl)
  kSynthesised,   // llm synthesis from the labels the envelopes carry
};

struct PipelineSettings {
  EnvelopeSource envelopes = EnvelopeSource::kGroundTruth;
  ContextSource context = ContextSource::kGroundTruth;
  std::string map_dir;                 // kMap only
  // "ceres" (superquadric LM fits), "bounding" (enclosing boxes) or "auto": bounding for the
  // ground truth (exact primitive surfaces, whose boxes are tight); for perceived clouds the
  // smaller of the Ceres fit and the box (envelopes/tightest_fitter.h).
  std::string fitter = "auto";
  int frames = 30, width = 640, height = 480;
  bool noise = true;                   // depth noise and camera-pose noise in the scan
  double pose_noise_m = 0.003, pose_noise_deg = 0.2;
  nlohmann::json llm = nlohmann::json::object();   // llm configuration (see llm/synth/llm_config.h)
};

// {"envelopes": "ground_truth"|"perception"|"map", "context": "ground_truth"|"synthesised",
//  "map_dir", "fitter", "frames", "width", "height", "noise", "pose_noise_m", "pose_noise_deg",
//  "llm": {...}}; throws robot::ConfigError("<where>: <field>: ...").
PipelineSettings parse_pipeline_settings(const nlohmann::json& j, const std::string& where);
nlohmann::json to_json(const PipelineSettings& p);
bool uses_scan(const PipelineSettings& p);    // the scene must be rendered and mapped

// A name as a path or id component: spaces and slashes become '_' ("cup of water" -> cup_of_water).
std::string underscored(std::string s);

// Where a case's artifacts live under cases_dir: the map of a (scene, seed, scan settings) and the
// context of a (scene, seed, held object, context settings). The settings go into the names as a
// short hash, so cases of one batch that scan or reason differently never share an artifact.
std::string case_map_dir(const std::string& cases_dir, const std::string& scene, std::uint64_t seed,
                         const PipelineSettings& p);
std::string case_context_path(const std::string& cases_dir, const std::string& scene, std::uint64_t seed,
                              const std::string& held, const PipelineSettings& p);

// Renders and maps the scene unless a complete map is already there (map.json is written last);
// returns the map directory. Throws with a one-line message.
std::string prepare_case_map(const sim::SceneDescription& scene, const PipelineSettings& p,
                             const std::string& cases_dir);

// The objects the envelope stage fits: from the scene description, or from the map (each object's
// fused cloud split into parts; named "<label>_<id>", supports recognised by label). The map's
// warnings (objects left out, bad frames) are appended to `warnings`.
std::vector<envelopes::ObjectPoints> case_objects(const sim::SceneDescription& scene, const PipelineSettings& p,
                                                  const std::string& cases_dir, double surface_spacing_m,
                                                  std::vector<std::string>* warnings);

// The semantic context for the held object among these objects' labels: the ground truth, or
// synthesised (written to the case's context.json and reused when present). Synthesis warnings
// (fallback decisions) are appended to `warnings`.
context::SemanticContext case_context(const sim::SceneDescription& scene, const std::string& held,
                                      const std::vector<envelopes::ObjectPoints>& objects, const PipelineSettings& p,
                                      const std::string& cases_path, const std::string& cases_dir,
                                      std::vector<std::string>* warnings);

// The envelope fitter the settings name.
std::unique_ptr<envelopes::EnvelopeFitter> make_case_fitter(const PipelineSettings& p);

// Where one case's inputs come from (the case fields of an episode's configuration).
struct CaseSource {
  std::string held;
  PipelineSettings pipeline;
  std::string cases_dir;               // maps and synthesised contexts
  std::string cases_path;              // the labelled dataset (ground-truth context)
  double surface_spacing_m = 0.01;     // ground-truth point density
  std::string context_path;            // a context file in place of the pipeline's; "" for none
};

// What every episode of a (scene, seed, held object) case filters with, whatever its filter mode:
// the semantic context, the envelopes fitted to the map (or to the ground truth) for it, and the
// warnings met on the way (map, synthesis).
struct CaseInputs {
  context::SemanticContext context;
  envelopes::Envelopes envelopes;
  std::vector<std::string> warnings;
  int context_defaults = 0;            // scene labels a --context file did not name (context_match.h)
};

// The steps every case's inputs end with, once its objects and in.context are known: the context
// checked against the episode (context_match.h: its warnings and default count added to in; throws
// std::runtime_error naming `where` for another held object's or scene's context) ...
void match_case_context(const std::string& held, const std::vector<envelopes::ObjectPoints>& objects,
                        const std::string& where, CaseInputs& in);
// ... and the envelopes fitted to the objects under it.
envelopes::Envelopes fit_case_envelopes(const sim::SceneDescription& scene,
                                        const std::vector<envelopes::ObjectPoints>& objects,
                                        const context::SemanticContext& context, const PipelineSettings& p);

// Maps the scan (unless mapped), synthesises or loads the context and fits the envelopes. A batch
// makes them once per case and shares them; a single run makes its own. `synthesis_lock`, if any,
// is held while the context is made (one LLM request at a time from a batch). Throws with a
// one-line message (robot::ConfigError, perception or synthesis errors).
CaseInputs prepare_case_inputs(const sim::SceneDescription& scene, const CaseSource& source,
                               std::mutex* synthesis_lock = nullptr);

}  // namespace semsafe::runner
