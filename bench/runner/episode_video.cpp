#include "bench/runner/episode_video.h"

#include <fcntl.h>
#include <unistd.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include "bench/runner/case_pipeline.h"
#include "bench/runner/episode.h"
#include "bench/runner/episode_video_draw.h"
#include "bench/runner/episode_video_log.h"
#include "core/io.h"
#include "render/renderer.h"
#include "robot/backend_config.h"
#include "sim/sim_model.h"

namespace semsafe::runner {
namespace {

namespace fs = std::filesystem;

// What the video needs from config.json; the episode's own settings for everything else.
struct EpisodeIdentity {
  std::string scene, held, filter;
  std::uint64_t seed = 0;
  bool monitor = false;
  double control_rate_hz = 45.0;
  std::string initial_pose = "ready";
  double surface_spacing_m = EpisodeConfig{}.surface_spacing_m;
  PipelineSettings pipeline;        // absent in episodes from before the case stage: ground truth
};

std::string string_field(const nlohmann::json& j, const char* key, const std::string& path) {
  if (!j.contains(key) || !j[key].is_string()) throw VideoError(path + ": '" + key + "' must be a string");
  return j[key].get<std::string>();
}

EpisodeIdentity read_identity(const std::string& path) {
  const nlohmann::json j = read_config_json(path);
  if (!j.is_object()) throw VideoError(path + ": must be a JSON object");
  EpisodeIdentity id;
  id.scene = string_field(j, "scene", path);
  id.held = string_field(j, "held", path);
  id.filter = string_field(j, "filter", path);
  if (!j.contains("seed") || !j["seed"].is_number_unsigned()) throw VideoError(path + ": 'seed' must be a non-negative integer");
  id.seed = j["seed"].get<std::uint64_t>();
  if (j.contains("monitor")) {
    if (!j["monitor"].is_boolean()) throw VideoError(path + ": 'monitor' must be true or false");
    id.monitor = j["monitor"].get<bool>();
  }
  if (j.contains("robot") && j["robot"].is_object()) {
    const auto& r = j["robot"];
    if (r.contains("control_rate_hz") && r["control_rate_hz"].is_number())
      id.control_rate_hz = r["control_rate_hz"].get<double>();
    if (r.contains("initial_pose") && r["initial_pose"].is_string()) id.initial_pose = r["initial_pose"].get<std::string>();
  }
  if (j.contains("pipeline")) id.pipeline = parse_pipeline_settings(j["pipeline"], path + ": pipeline");
  // Not written by episodes yet; the episode's default is what they used.
  if (j.contains("surface_spacing_m") && j["surface_spacing_m"].is_number())
    id.surface_spacing_m = j["surface_spacing_m"].get<double>();
  return id;
}

// A perceived episode's map must still be there: the video never re-runs perception behind the
// user's back (it would write into the cases directory and could differ from what the filter saw).
void require_existing_map(const EpisodeIdentity& id, const sim::SceneDescription& scene, const std::string& cases_dir) {
  if (!uses_scan(id.pipeline)) return;
  const std::string map = case_map_dir(cases_dir, scene.name, id.seed, id.pipeline) + "/map.json";
  if (!fs::exists(map))
    throw VideoError(map + ": the episode's map is missing (pass the cases directory it was run with)");
}

// A temporary .mp4 beside the target (the FFmpeg writer picks the container from the extension),
// removed unless commit() renamed it into place.
class TemporaryVideo {
 public:
  explicit TemporaryVideo(const std::string& target) : target_(target) {
    const fs::path t(target);
    if (t.has_parent_path()) core::make_directories(t.parent_path().string());
    path_ = (t.parent_path() / ("." + t.stem().string() + ".tmp-" + std::to_string(::getpid()) + ".mp4")).string();
  }
  ~TemporaryVideo() {
    std::error_code ec;
    if (!committed_) fs::remove(path_, ec);
  }
  const std::string& path() const { return path_; }
  void commit() {
    const int fd = ::open(path_.c_str(), O_RDONLY);
    if (fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
    std::error_code ec;
    if (fs::file_size(path_, ec) == 0 || ec) throw VideoError(target_ + ": the MP4 writer produced no data");
    fs::rename(path_, target_, ec);
    if (ec) throw VideoError(target_ + ": cannot rename the finished video into place (" + ec.message() + ")");
    committed_ = true;
  }

 private:
  std::string target_, path_;
  bool committed_ = false;
};

cv::VideoWriter open_writer(const std::string& path, const std::string& target, double fps, int width, int height) {
  if (!cv::videoio_registry::hasBackend(cv::CAP_FFMPEG))
    throw VideoError(target + ": cannot write MP4: this OpenCV has no FFmpeg video I/O backend");
  cv::VideoWriter w(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, cv::Size(width, height));
  if (!w.isOpened()) throw VideoError(target + ": cannot write MP4: OpenCV's FFmpeg writer refused fourcc mp4v");
  return w;
}

// The cameras chosen per scene (see default_video_camera).
const VideoCamera kTabletopCamera{Eigen::Vector3d(2.0, -1.3, 1.45), Eigen::Vector3d(0.4, 0.0, 0.4)};
const std::map<std::string, VideoCamera>& scene_cameras() {
  static const std::map<std::string, VideoCamera> cameras = {
      // The wall cabinet (x 0.7..1.0 m, z 0.75..1.15 m) stands between a front camera and the arm.
      {"kitchen", {Eigen::Vector3d(0.55, -1.9, 1.05), Eigen::Vector3d(0.45, 0.0, 0.35)}},
  };
  return cameras;
}

// The options' camera, completed from the scene's default where a part is unset.
VideoCamera chosen_camera(const VideoOptions& o, const std::string& scene_name) {
  const VideoCamera d = default_video_camera(scene_name);
  return {o.camera_position.value_or(d.position), o.camera_lookat.value_or(d.lookat)};
}

}  // namespace

VideoCamera default_video_camera(const std::string& scene_name) {
  const auto it = scene_cameras().find(scene_name);
  return it != scene_cameras().end() ? it->second : kTabletopCamera;
}

render::CameraView camera_view(const Eigen::Vector3d& position, const Eigen::Vector3d& lookat) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  const Eigen::Vector3d d = lookat - position;
  render::CameraView v;
  v.lookat = lookat;
  v.distance_m = d.norm();
  v.azimuth_deg = std::atan2(d.y(), d.x()) * kDeg;
  v.elevation_deg = std::asin(d.z() / d.norm()) * kDeg;
  return v;
}

void check_video_options(const VideoOptions& o, const std::string& mp4_path) {
  if (o.every < 1) throw VideoError("video options: every must be at least 1");
  // MPEG-4 part 2 needs even frame sizes.
  if (o.width < 16 || o.height < 16 || o.width % 2 || o.height % 2)
    throw VideoError("video options: width and height must be even and at least 16 (got " + std::to_string(o.width) + "x" +
                     std::to_string(o.height) + ")");
  if (!(o.fps >= 0) || !std::isfinite(o.fps)) throw VideoError("video options: fps must be positive (or 0 for real time)");
  if (!(o.h_far > 0)) throw VideoError("video options: h_far must be positive");
  // Unset parts come from the scene's camera, which is checked by its test; a half-given camera is
  // checked when the scene is known.
  if (o.camera_position && o.camera_lookat && (*o.camera_position - *o.camera_lookat).norm() < 1e-3)
    throw VideoError("video options: camera position and look-at point coincide");
  if (fs::path(mp4_path).extension() != ".mp4") throw VideoError(mp4_path + ": the video file must end in .mp4");
}

VideoSummary write_episode_video(const std::string& dir, const std::string& mp4_path, const VideoOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  check_video_options(o, mp4_path);
  const EpisodeIdentity id = read_identity(dir + "/config.json");

  // Scene, model and envelopes exactly as run_episode builds them from the same inputs.
  const auto scene = sim::load_scene(id.scene, id.seed);
  const auto held = sim::load_held_object(id.held);
  const auto model = sim::SimModel::build(scene, held);
  CaseSource source;   // the episode's own context, and its map
  source.held = id.held;
  source.pipeline = id.pipeline;
  source.cases_dir = o.cases_dir.empty() ? dir + "/case" : o.cases_dir;
  source.surface_spacing_m = id.surface_spacing_m;
  source.context_path = dir + "/context.json";
  require_existing_map(id, scene, source.cases_dir);
  const auto env = prepare_case_inputs(scene, source).envelopes;
  std::vector<std::string> groups;
  std::vector<geometry::SuperquadricUnion> members;
  for (const auto& e : env.semantic) {
    groups.push_back("h_sem_" + e.name());
    members.push_back(e.members);
  }
  const auto steps = video::read_logged_steps(dir + "/steps.jsonl", groups);

  const mjModel* m = model->model();
  std::unique_ptr<mjData, void (*)(mjData*)> data(mj_makeData(m), mj_deleteData);
  const int key = model->keyframe(id.initial_pose);
  if (key >= 0) mj_resetDataKeyframe(m, data.get(), key);   // fingers as in the episode
  else mj_resetData(m, data.get());

  render::Renderer renderer(*model, o.width, o.height);
  const VideoCamera camera = chosen_camera(o, scene.name);
  if ((camera.position - camera.lookat).norm() < 1e-3)
    throw VideoError("video options: camera position and look-at point coincide (scene " + scene.name + "'s default fills the unset one)");
  const render::CameraView view = camera_view(camera.position, camera.lookat);
  const double fps = o.fps > 0 ? o.fps : id.control_rate_hz / o.every;
  TemporaryVideo tmp(mp4_path);
  cv::VideoWriter writer = open_writer(tmp.path(), mp4_path, fps, o.width, o.height);

  const video::OverlayHeader header{scene.name, id.held, id.filter + (id.monitor ? " (monitor)" : ""),
                                    static_cast<int>(steps.size()), o.h_far};
  std::unique_ptr<video::EnvelopeOverlay> overlay;
  render::RgbdFrame frame;
  cv::Mat bgr;
  VideoSummary summary;
  for (size_t i = 0; i < steps.size(); i += static_cast<size_t>(o.every)) {
    const auto& step = steps[i];
    for (int j = 0; j < 7; ++j) data->qpos[model->arm_qpos(j)] = step.q[j];
    mj_forward(m, data.get());
    renderer.render(data.get(), view, frame);
    // The camera is fixed: the envelopes' projection is computed once.
    if (!overlay) overlay = std::make_unique<video::EnvelopeOverlay>(members, renderer.intrinsics(), frame.T_world_cam);
    cv::cvtColor(frame.color, bgr, cv::COLOR_RGB2BGR);
    if (o.draw_envelopes) overlay->draw(bgr, frame.depth_m, step.h_envelope, step.envelope_logged, o.h_far);
    video::draw_step_overlay(bgr, step, static_cast<int>(i), header);
    writer.write(bgr);
    ++summary.frames;
  }
  writer.release();
  tmp.commit();
  summary.fps = fps;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace semsafe::runner
