#include "bench/runner/case_pipeline.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include "bench/runner/context_match.h"
#include "bench/runner/ground_truth_context.h"
#include "bench/runner/ground_truth_objects.h"
#include "core/hash.h"
#include "core/io.h"
#include "core/key_check.h"
#include "envelopes/bounding_fitter.h"
#include "envelopes/tightest_fitter.h"
#include "llm/synth/evaluation.h"
#include "llm/synth/llm_config.h"
#include "perception/map_io.h"
#include "perception/part_split.h"
#include "perception/pipeline.h"
#include "perception/scene_scan.h"
#include "perception/superquadric_fit.h"
#include "render/dataset.h"
#include "robot/backend_config.h"

namespace semsafe::runner {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Labels of the surfaces other objects stand on: "under" stops at their top. A map does not know
// which object is the support, so the label decides (the scene description marks it itself).
bool is_support_label(const std::string& label) {
  static const char* const kSupports[] = {"table", "kitchen counter", "counter", "countertop", "desk", "workbench"};
  const std::string l = lower(label);
  return std::any_of(std::begin(kSupports), std::end(kSupports), [&](const char* s) { return l == s; });
}

EnvelopeSource parse_envelope_source(const std::string& s, const std::string& where) {
  if (s == "ground_truth") return EnvelopeSource::kGroundTruth;
  if (s == "perception") return EnvelopeSource::kPerception;
  if (s == "map") return EnvelopeSource::kMap;
  throw robot::ConfigError(where + ": envelopes: unknown source '" + core::one_line(s, 40) + "' (ground_truth, perception, map)");
}
const char* to_string(EnvelopeSource s) {
  switch (s) {
    case EnvelopeSource::kGroundTruth: return "ground_truth";
    case EnvelopeSource::kPerception: return "perception";
    case EnvelopeSource::kMap: return "map";
  }
  return "ground_truth";
}
ContextSource parse_context_source(const std::string& s, const std::string& where) {
  if (s == "ground_truth") return ContextSource::kGroundTruth;
  if (s == "synthesised" || s == "synthesized") return ContextSource::kSynthesised;
  throw robot::ConfigError(where + ": context: unknown source '" + core::one_line(s, 40) + "' (ground_truth, synthesised)");
}
const char* to_string(ContextSource s) { return s == ContextSource::kGroundTruth ? "ground_truth" : "synthesised"; }

std::string string_field(const nlohmann::json& j, const char* key, const std::string& fallback, const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_string()) throw robot::ConfigError(where + ": '" + key + "' must be a string");
  return j[key].get<std::string>();
}
double number_field(const nlohmann::json& j, const char* key, double fallback, const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number()) throw robot::ConfigError(where + ": '" + key + "' must be a number");
  return j[key].get<double>();
}

std::string map_source_dir(const PipelineSettings& p, const std::string& cases_dir, const sim::SceneDescription& scene) {
  return p.envelopes == EnvelopeSource::kMap ? p.map_dir : case_map_dir(cases_dir, scene.name, scene.seed, p);
}

std::string case_dir(const std::string& cases_dir, const std::string& scene, std::uint64_t seed) {
  return cases_dir + "/" + underscored(scene) + "__" + std::to_string(seed);
}

std::string short_hash(const nlohmann::json& j) { return core::hex64(core::fnv1a64(j.dump())).substr(0, 8); }

nlohmann::json scan_key(const PipelineSettings& p) {   // the settings a map depends on
  return {{"frames", p.frames}, {"width", p.width}, {"height", p.height}, {"noise", p.noise},
          {"pose_noise_m", p.pose_noise_m}, {"pose_noise_deg", p.pose_noise_deg}};
}

}  // namespace

PipelineSettings parse_pipeline_settings(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw robot::ConfigError(where + ": must be a JSON object");
  if (const auto unknown = core::unknown_key_in(j, {"envelopes", "context", "map_dir", "fitter", "frames", "width", "height",
                                                    "noise", "pose_noise_m", "pose_noise_deg", "llm"}))
    throw robot::ConfigError(where + ": " + *unknown);
  PipelineSettings p;
  p.envelopes = parse_envelope_source(string_field(j, "envelopes", "ground_truth", where), where);
  p.context = parse_context_source(string_field(j, "context", "ground_truth", where), where);
  p.map_dir = string_field(j, "map_dir", "", where);
  if (p.envelopes == EnvelopeSource::kMap && p.map_dir.empty())
    throw robot::ConfigError(where + ": envelopes 'map' needs 'map_dir' (a folder written by semsafe map)");
  p.fitter = string_field(j, "fitter", p.fitter, where);
  if (p.fitter != "auto" && p.fitter != "ceres" && p.fitter != "bounding")
    throw robot::ConfigError(where + ": fitter: unknown '" + core::one_line(p.fitter, 40) + "' (auto, ceres, bounding)");
  // Checked as numbers before the conversion: an int cannot hold 1e300.
  const double frames = number_field(j, "frames", p.frames, where);
  const double width = number_field(j, "width", p.width, where);
  const double height = number_field(j, "height", p.height, where);
  if (!(frames >= 2 && width >= 64 && height >= 48))
    throw robot::ConfigError(where + ": need frames >= 2 and an image of at least 64x48");
  // A scan of 10 000 frames at 4096x4096 is already hours and gigabytes; more is a typo.
  if (frames > 10000 || width > 4096 || height > 4096)
    throw robot::ConfigError(where + ": need frames <= 10000 and an image of at most 4096x4096");
  p.frames = static_cast<int>(frames);
  p.width = static_cast<int>(width);
  p.height = static_cast<int>(height);
  if (j.contains("noise")) {
    if (!j["noise"].is_boolean()) throw robot::ConfigError(where + ": 'noise' must be true or false");
    p.noise = j["noise"].get<bool>();
  }
  p.pose_noise_m = number_field(j, "pose_noise_m", p.pose_noise_m, where);
  p.pose_noise_deg = number_field(j, "pose_noise_deg", p.pose_noise_deg, where);
  // Camera pose noise of a handheld scan: millimetres to centimetres and a degree or two; beyond
  // 0.5 m or 45 degrees there is no map left to make.
  const auto check_range = [&](double v, double hi, const char* key) {
    if (v >= 0 && v <= hi) return;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", hi);
    throw robot::ConfigError(where + ": '" + key + "' must lie in [0, " + buf + "]");
  };
  check_range(p.pose_noise_m, render::kMaxPoseNoiseM, "pose_noise_m");
  check_range(p.pose_noise_deg, render::kMaxPoseNoiseDeg, "pose_noise_deg");
  if (j.contains("llm")) {
    if (core::json_depth(j["llm"]) > core::kMaxJsonDepth)   // copying it would recurse that deep
      throw robot::ConfigError(where + ": llm: nested more than " + std::to_string(core::kMaxJsonDepth) + " levels deep");
    p.llm = j["llm"];
    try {
      llm::llm_config_from_json(p.llm, where + ": llm");   // errors now, not in a worker
    } catch (const std::exception& e) {   // one line, however long a key the llm reader echoes
      throw robot::ConfigError(core::one_line(e.what(), 300));
    }
  }
  return p;
}

nlohmann::json to_json(const PipelineSettings& p) {
  return {{"envelopes", to_string(p.envelopes)}, {"context", to_string(p.context)}, {"map_dir", p.map_dir},
          {"fitter", p.fitter}, {"frames", p.frames}, {"width", p.width}, {"height", p.height}, {"noise", p.noise},
          {"pose_noise_m", p.pose_noise_m}, {"pose_noise_deg", p.pose_noise_deg}, {"llm", p.llm}};
}

std::string underscored(std::string s) {
  for (char& c : s)
    if (c == ' ' || c == '/') c = '_';
  return s;
}

bool uses_scan(const PipelineSettings& p) { return p.envelopes == EnvelopeSource::kPerception; }

std::string case_map_dir(const std::string& cases_dir, const std::string& scene, std::uint64_t seed,
                         const PipelineSettings& p) {
  return case_dir(cases_dir, scene, seed) + "/map__" + short_hash(scan_key(p));
}

std::string case_context_path(const std::string& cases_dir, const std::string& scene, std::uint64_t seed,
                              const std::string& held, const PipelineSettings& p) {
  // The context is synthesised from the map's labels, so the scan settings are part of its key.
  const nlohmann::json key = {{"scan", scan_key(p)}, {"llm", p.llm}};
  return case_dir(cases_dir, scene, seed) + "/context__" + underscored(held) + "__" + short_hash(key) + ".json";
}

std::string prepare_case_map(const sim::SceneDescription& scene, const PipelineSettings& p,
                             const std::string& cases_dir) {
  const std::string map_dir = case_map_dir(cases_dir, scene.name, scene.seed, p);
  if (fs::exists(map_dir + "/map.json")) return map_dir;
  render::RenderSettings rs =
      render::scan_settings(p.width, p.height, p.frames, scene.seed, p.noise, p.pose_noise_m, p.pose_noise_deg);
  rs.shadows = false;   // the map uses depth and segmentation only
  // Rendered and fused in memory: the same map as a dataset folder read back, without the images.
  const auto map = perception::map_scene_scan(scene, rs);
  perception::save_map(map, map_dir, {{"dataset", "(scanned in memory)"},
                                      {"segmentation", perception::kSceneScanSegmentation},
                                      {"pipeline", to_json(p)}});
  return map_dir;
}

std::vector<envelopes::ObjectPoints> case_objects(const sim::SceneDescription& scene, const PipelineSettings& p,
                                                  const std::string& cases_dir, double surface_spacing_m,
                                                  std::vector<std::string>* warnings) {
  if (p.envelopes == EnvelopeSource::kGroundTruth) return ground_truth_objects(scene, surface_spacing_m);
  const std::string dir = uses_scan(p) ? prepare_case_map(scene, p, cases_dir) : map_source_dir(p, cases_dir, scene);
  const perception::MapResult map = perception::load_map(dir);
  if (warnings)
    for (const auto& w : map.warnings) warnings->push_back("map " + dir + ": " + w);
  std::vector<envelopes::ObjectPoints> out;
  for (const auto& o : map.objects) {
    envelopes::ObjectPoints obj;
    obj.name = underscored(o.label) + "_" + std::to_string(o.id);
    obj.label = o.label;
    obj.is_support = is_support_label(o.label);
    perception::PointList cloud;
    cloud.reserve(o.cloud.size());
    for (const auto& pt : o.cloud) cloud.push_back(pt.cast<double>());
    if (cloud.size() < 4) {
      if (warnings) warnings->push_back("map " + dir + ": object " + obj.name + " has fewer than 4 points; no envelope");
      continue;
    }
    // The cameras' positions let the split keep a box seen from some sides whole (part_split.h).
    for (auto& part : perception::split_into_parts(cloud, {}, o.viewpoints)) {
      if (part.size() < 4) continue;   // too small to fit alone: still covered by the bounding part below
      obj.parts.push_back(std::move(part));
    }
    if (obj.parts.empty()) obj.parts.push_back(cloud);
    out.push_back(std::move(obj));
  }
  return out;
}

context::SemanticContext case_context(const sim::SceneDescription& scene, const std::string& held,
                                      const std::vector<envelopes::ObjectPoints>& objects, const PipelineSettings& p,
                                      const std::string& cases_path, const std::string& cases_dir,
                                      std::vector<std::string>* warnings) {
  std::vector<std::string> labels;
  for (const auto& o : objects)
    if (std::find(labels.begin(), labels.end(), o.label) == labels.end()) labels.push_back(o.label);
  if (p.context == ContextSource::kGroundTruth) return ground_truth_context(cases_path, held, labels);
  const std::string path = case_context_path(cases_dir, scene.name, scene.seed, held, p);
  if (!fs::exists(path)) {
    const auto config = llm::llm_config_from_json(p.llm, "pipeline: llm");
    core::make_directories(fs::path(path).parent_path().string());
    core::write_file_atomic(path, llm::synth_context_json(config, {held, labels, scene.description}));
  }
  auto context = context::load_context(path);
  if (warnings)
    for (const auto& w : context.warnings) warnings->push_back("context " + path + ": " + w);
  return context;
}

std::unique_ptr<envelopes::EnvelopeFitter> make_case_fitter(const PipelineSettings& p) {
  const bool bounding = p.fitter == "bounding" || (p.fitter == "auto" && p.envelopes == EnvelopeSource::kGroundTruth);
  if (bounding) return std::make_unique<envelopes::BoundingSuperquadricFitter>();
  if (p.fitter == "ceres") return std::make_unique<perception::CeresSuperquadricFitter>();
  // auto on perceived clouds: the Ceres superquadric unless the enclosing box is smaller (both
  // enclose every point with the margin, so the tighter one is as safe and blocks less).
  std::vector<std::unique_ptr<envelopes::EnvelopeFitter>> candidates;
  candidates.push_back(std::make_unique<perception::CeresSuperquadricFitter>());
  candidates.push_back(std::make_unique<envelopes::BoundingSuperquadricFitter>());
  return std::make_unique<envelopes::TightestFitter>(std::move(candidates));
}

void match_case_context(const std::string& held, const std::vector<envelopes::ObjectPoints>& objects,
                        const std::string& where, CaseInputs& in) {
  const ContextMatch match = match_context_to_episode(in.context, held, objects, where);
  in.warnings.insert(in.warnings.end(), match.warnings.begin(), match.warnings.end());
  in.context_defaults = static_cast<int>(match.defaulted_labels.size());
}

envelopes::Envelopes fit_case_envelopes(const sim::SceneDescription& scene,
                                        const std::vector<envelopes::ObjectPoints>& objects,
                                        const context::SemanticContext& context, const PipelineSettings& p) {
  const auto fitter = make_case_fitter(p);
  return envelopes::build_envelopes(objects, context, envelope_workspace(scene), *fitter);
}

CaseInputs prepare_case_inputs(const sim::SceneDescription& scene, const CaseSource& source,
                               std::mutex* synthesis_lock) {
  CaseInputs in;
  const auto objects = case_objects(scene, source.pipeline, source.cases_dir, source.surface_spacing_m, &in.warnings);
  if (!source.context_path.empty()) {
    in.context = context::load_context(source.context_path);
  } else {
    std::unique_lock<std::mutex> lock;
    if (synthesis_lock) lock = std::unique_lock<std::mutex>(*synthesis_lock);
    in.context = case_context(scene, source.held, objects, source.pipeline, source.cases_path, source.cases_dir,
                              &in.warnings);
  }
  // Whatever its source, the context must be this episode's (a user's file most of all).
  const std::string where = source.context_path.empty() ? "context (" + std::string(to_string(source.pipeline.context)) + ")"
                                                        : source.context_path;
  match_case_context(source.held, objects, where, in);
  in.envelopes = fit_case_envelopes(scene, objects, in.context, source.pipeline);
  return in;
}

}  // namespace semsafe::runner
