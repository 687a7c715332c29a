#include "render/dataset.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>
#include <unistd.h>

#include "core/io.h"
#include "core/output_dir.h"
#include "render/renderer.h"
#include "sim/sim_model.h"

namespace semsafe::render {
namespace fs = std::filesystem;
namespace {

std::string frame_name(int i) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d.png", i);
  return buf;
}

void write_png(const std::string& path, const cv::Mat& image) {
  if (!cv::imwrite(path, image)) throw core::IoError(path + ": cannot write PNG");
}

Eigen::Isometry3d perturb(const Eigen::Isometry3d& T, double sigma_m, double sigma_deg, std::mt19937_64& rng) {
  if (sigma_m <= 0 && sigma_deg <= 0) return T;
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Vector3d dp(g(rng), g(rng), g(rng));
  const Eigen::Vector3d dr(g(rng), g(rng), g(rng));
  Eigen::Isometry3d out = T;
  out.translation() += sigma_m * dp;
  const double angle = sigma_deg * M_PI / 180.0 * dr.norm();
  if (angle > 0) out.linear() = Eigen::AngleAxisd(angle, dr.normalized()).toRotationMatrix() * T.linear();
  return out;
}

nlohmann::json settings_json(const RenderSettings& s, const OrbitSettings& orbit) {
  return {{"width", s.width}, {"height", s.height}, {"frames", s.frames}, {"held", s.held},
          {"robot_pose", s.robot_pose}, {"seed", s.seed}, {"shadows", s.shadows},
          {"noise", {{"depth_noise", s.depth_noise}, {"sigma_base_m", s.noise.sigma_base_m},
                     {"sigma_quadratic_per_m", s.noise.sigma_quadratic_per_m}, {"edge_jump_m", s.noise.edge_jump_m},
                     {"edge_dropout_prob", s.noise.edge_dropout_prob},
                     {"random_dropout_prob", s.noise.random_dropout_prob},
                     {"pose_noise_m", s.pose_noise_m}, {"pose_noise_deg", s.pose_noise_deg}}},
          {"orbit", {{"lookat", {orbit.lookat.x(), orbit.lookat.y(), orbit.lookat.z()}},
                     {"distance_m", orbit.distance_m}, {"azimuth_start_deg", orbit.azimuth_start_deg},
                     {"azimuth_end_deg", orbit.azimuth_end_deg}, {"elevation_min_deg", orbit.elevation_min_deg},
                     {"elevation_max_deg", orbit.elevation_max_deg}}}};
}

}  // namespace

struct SceneScan::State {
  RenderSettings settings;
  std::unique_ptr<sim::SimModel> sim;
  std::unique_ptr<mjData, void (*)(mjData*)> data{nullptr, mj_deleteData};
  std::unique_ptr<Renderer> renderer;
  OrbitSettings orbit;
  std::vector<CameraView> views;
  std::mt19937_64 pose_rng;
  RgbdFrame frame;   // the renderer's float depth, reused
  int next = 0;
};

SceneScan::SceneScan(const sim::SceneDescription& scene, const RenderSettings& s) : state_(std::make_unique<State>()) {
  if (s.frames < 1) throw RenderError("frames must be at least 1");
  State& st = *state_;
  st.settings = s;
  st.pose_rng.seed(s.seed ^ 0x9e3779b97f4a7c15ull);
  st.sim = sim::SimModel::build(scene, sim::load_held_object(s.held));
  const mjModel* m = st.sim->model();
  const int key = st.sim->keyframe(s.robot_pose);
  if (key < 0) throw RenderError("unknown robot pose keyframe '" + s.robot_pose + "' (home, ready)");
  st.data.reset(mj_makeData(m));
  mj_resetDataKeyframe(m, st.data.get(), key);
  mj_forward(m, st.data.get());
  st.renderer = std::make_unique<Renderer>(*st.sim, s.width, s.height);
  st.renderer->set_shadows(s.shadows);
  st.orbit = s.orbit.value_or(scene.scan);
  st.views = orbit_trajectory(st.orbit, s.frames);
}

SceneScan::~SceneScan() = default;

int SceneScan::frames() const { return state_->settings.frames; }
const Intrinsics& SceneScan::intrinsics() const { return state_->renderer->intrinsics(); }
const OrbitSettings& SceneScan::orbit() const { return state_->orbit; }
const std::string& SceneScan::model_identity() const { return state_->sim->identity(); }

bool SceneScan::next(ScanFrame& out) {
  State& st = *state_;
  if (st.next >= st.settings.frames) return false;
  const int i = st.next++;
  st.renderer->render(st.data.get(), st.views[static_cast<size_t>(i)], st.frame);
  if (st.settings.depth_noise)
    apply_depth_noise(st.frame.depth_m, st.settings.noise, st.settings.seed * 1000003ull + static_cast<std::uint64_t>(i));
  out.index = i;
  st.frame.color.copyTo(out.color);
  st.frame.seg.copyTo(out.seg);
  // Millimetres, rounded; depths beyond 65.535 m cannot occur (far plane 8 m).
  st.frame.depth_m.convertTo(out.depth_mm, CV_16UC1, 1000.0, 0.5);
  const Eigen::Isometry3d T = perturb(st.frame.T_world_cam, st.settings.pose_noise_m, st.settings.pose_noise_deg, st.pose_rng);
  const Eigen::Quaterniond q(T.linear());
  std::ostringstream line;
  line.precision(9);
  line << i << ' ' << T.translation().x() << ' ' << T.translation().y() << ' ' << T.translation().z() << ' ' << q.x()
       << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  out.pose_line = line.str();
  return true;
}

namespace {

// What render_dataset writes into its folder; dataset.json, its completion mark, comes last.
const char* const kDatasetEntries[] = {"color", "depth", "seg", "intrinsics.json", "objects.json",
                                       "poses.txt", "associations.txt", "dataset.json"};

bool is_dataset_entry(const std::string& name) {
  for (const char* e : kDatasetEntries)
    if (name == e) return true;
  return false;
}

// A folder render_dataset may write into: absent, empty, or holding only a dataset of ours (and
// the output marker, lock and temporaries of a semsafe command). Anything else is the user's.
void check_dataset_target(const fs::path& target) {
  std::error_code ec;
  if (!fs::exists(target, ec)) return;
  if (!fs::is_directory(target, ec)) throw RenderError(target.string() + ": exists and is not a folder (nothing was changed)");
  for (const auto& entry : fs::directory_iterator(target)) {
    const std::string name = entry.path().filename().string();
    if (!is_dataset_entry(name) && !core::is_semsafe_entry(name))
      throw RenderError(target.string() + ": holds '" + name +
                        "', which is not part of a semsafe dataset (give a new or empty folder; nothing was changed)");
  }
}

}  // namespace

DatasetSummary render_dataset(const sim::SceneDescription& scene, const RenderSettings& s,
                              const std::string& out_dir, core::Progress* progress) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path target(out_dir);
  check_dataset_target(target);
  const bool created = !fs::exists(target);
  SceneScan scan(scene, s);
  const OrbitSettings& orbit = scan.orbit();

  // Staged inside the target, so nothing outside the folder the user named is ever touched.
  const fs::path staging = target / (".render.partial-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(staging, ec);   // this process's own, from an earlier call
  for (const char* sub : {"color", "depth", "seg"}) core::make_directories((staging / sub).string());

  std::ostringstream poses, assoc;
  ScanFrame frame;
  cv::Mat bgr;
  try {
    while (scan.next(frame)) {
      cv::cvtColor(frame.color, bgr, cv::COLOR_RGB2BGR);
      const std::string name = frame_name(frame.index);
      write_png((staging / "color" / name).string(), bgr);
      write_png((staging / "depth" / name).string(), frame.depth_mm);
      write_png((staging / "seg" / name).string(), frame.seg);
      poses << frame.pose_line;
      assoc << frame.index << " color/" << name << " depth/" << name << " seg/" << name << '\n';
      if (progress) progress->done(scene.name + " frame " + std::to_string(frame.index));
    }
    const Intrinsics& K = scan.intrinsics();
    nlohmann::json intr = {{"width", K.width}, {"height", K.height}, {"fx", K.fx}, {"fy", K.fy},
                           {"cx", K.cx}, {"cy", K.cy}, {"depth_scale", 1000.0},
                           {"near", K.near_m}, {"far", K.far_m}};
    nlohmann::json objects = nlohmann::json::array();
    for (const auto& o : scene.objects)
      objects.push_back({{"instance_id", o.instance_id}, {"name", o.name}, {"label", o.label}});
    nlohmann::json meta = {{"format", "semsafe-rgbd-1"}, {"scene", scene.name}, {"scene_seed", scene.seed},
                           {"scene_file", scene.source_path}, {"model", scan.model_identity()},
                           {"frames", s.frames}, {"robot_instance_id", sim::kRobotInstance},
                           {"settings", settings_json(s, orbit)}};
    core::write_file_atomic((staging / "intrinsics.json").string(), intr.dump(2) + "\n");
    core::write_file_atomic((staging / "objects.json").string(), objects.dump(2) + "\n");
    core::write_file_atomic((staging / "poses.txt").string(), poses.str());
    core::write_file_atomic((staging / "associations.txt").string(), assoc.str());
    core::write_file_atomic((staging / "dataset.json").string(), meta.dump(2) + "\n");
    // The previous dataset (ours: check_dataset_target) goes, completion mark first; the new one
    // comes in with its completion mark last.
    fs::remove(target / "dataset.json");
    for (const char* e : kDatasetEntries) fs::remove_all(target / e);
    for (const char* e : kDatasetEntries) fs::rename(staging / e, target / e);
    fs::remove(staging);
  } catch (...) {
    fs::remove_all(staging, ec);
    if (created) fs::remove(target, ec);   // only if empty: what we created and nothing else
    throw;
  }
  DatasetSummary summary;
  summary.frames = s.frames;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

RenderSettings scan_settings(int width, int height, int frames, std::uint64_t seed, bool noise, double pose_noise_m,
                             double pose_noise_deg) {
  RenderSettings rs;
  rs.width = width;
  rs.height = height;
  rs.frames = frames;
  rs.seed = seed;
  rs.depth_noise = noise;
  rs.pose_noise_m = noise ? pose_noise_m : 0.0;
  rs.pose_noise_deg = noise ? pose_noise_deg : 0.0;
  return rs;
}

}  // namespace semsafe::render
