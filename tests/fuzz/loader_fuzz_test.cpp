// Every loader of user files, fed thousands of seeded mutations of a valid input (fuzz/mutator.h):
// each must end in success or in a std::exception whose message is one line naming the file,
// never a crash, a hang, another exception type or a message without the file. The count of
// mutations tried is printed and recorded as the test property "mutations".
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>

#include "bench/runner/episode.h"
#include "core/io.h"
#include "filter/filter_settings.h"
#include "fuzz/mutator.h"
#include "llm/synth/answer_schema.h"
#include "llm/synth/llm_config.h"
#include "perception/dataset_reader.h"
#include "sim/held_object.h"
#include "sim/scene.h"

namespace semsafe::fuzz {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// How many mutations each loader gets: together about 20 s on two cores in a Release build.
constexpr int kSceneMutations = 6000;
constexpr int kConfigMutations = 3000;
constexpr int kCatalogueMutations = 3000;
constexpr int kDatasetMutations = 1500;
constexpr int kAnswerMutations = 10000;
// One loader call taking longer than this is a hang, not a slow file.
constexpr double kMaxCallSeconds = 5.0;
constexpr std::size_t kMaxMessageChars = 1000;
constexpr int kMaxReportedFailures = 5;

// Runs the loader on each mutation and checks how it ended.
class Campaign {
 public:
  Campaign(std::string target, std::uint64_t seed) : target_(std::move(target)), mutator_(seed) {}
  Mutator& mutator() { return mutator_; }

  // `input` is what the loader got (shown on failure), `file` what its message must name.
  void run(const std::string& input, const std::string& file, const std::function<void()>& load) {
    ++tried_;
    const auto start = std::chrono::steady_clock::now();
    std::string problem;
    try {
      load();
      ++succeeded_;
    } catch (const std::exception& e) {
      ++refused_;
      const std::string msg = e.what();
      if (msg.find('\n') != std::string::npos) problem = "message of several lines";
      else if (msg.find(file) == std::string::npos) problem = "message does not name " + file;
      else if (msg.size() > kMaxMessageChars) problem = "message of " + std::to_string(msg.size()) + " characters";
      if (!problem.empty()) problem += ": " + msg.substr(0, 300);
    } catch (...) {
      problem = "an exception that is no std::exception";
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (problem.empty() && seconds > kMaxCallSeconds) problem = "took " + std::to_string(seconds) + " s";
    if (!problem.empty() && ++failures_ <= kMaxReportedFailures)
      ADD_FAILURE() << target_ << " mutation " << tried_ << " (" << mutator_.last() << "): " << problem
                    << "\n  input starts: " << input.substr(0, 200);
  }

  // Prints and records the count ("mutations" in the test's XML output).
  void report() const {
    std::cout << "[ fuzz ] " << target_ << ": " << tried_ << " mutations tried, " << succeeded_ << " loaded, "
              << refused_ << " refused with a one-line error\n";
    ::testing::Test::RecordProperty("mutations", tried_);
    ::testing::Test::RecordProperty("loaded", succeeded_);
    EXPECT_GT(refused_, tried_ / 4) << "the mutations should break most inputs";
  }

 private:
  std::string target_;
  Mutator mutator_;
  int tried_ = 0, succeeded_ = 0, refused_ = 0, failures_ = 0;
};

// A scratch folder in memory where there is one (/dev/shm): rewriting a file thousands of times
// on a disk file system waits for the disk (ext4 flushes a truncated-and-rewritten file on close).
class ScratchDir {
 public:
  ScratchDir() {
    const fs::path base = fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    std::random_device rd;
    path_ = base / ("semsafe-fuzz-" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string path() const { return path_.string(); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// A plain write: the atomic, synced one costs milliseconds, and thousands of them add up.
void write_text(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// SEMSAFE_DATA_DIR pointed at a folder of the test's for as long as it lives.
class DataDirOverride {
 public:
  explicit DataDirOverride(const std::string& dir) {
    if (const char* old = std::getenv("SEMSAFE_DATA_DIR")) old_ = old;
    setenv("SEMSAFE_DATA_DIR", dir.c_str(), 1);
  }
  ~DataDirOverride() {
    if (old_.empty()) unsetenv("SEMSAFE_DATA_DIR");
    else setenv("SEMSAFE_DATA_DIR", old_.c_str(), 1);
  }

 private:
  std::string old_;
};

TEST(LoaderFuzz, SceneFiles) {
  std::vector<std::string> bases;
  for (const auto& name : sim::list_scenes()) bases.push_back(core::read_text_file(sim::scenes_dir() + "/" + name + ".json"));
  ASSERT_FALSE(bases.empty());
  Campaign c("scene", 0x5ce7e);
  for (int i = 0; i < kSceneMutations; ++i) {
    const std::string text = c.mutator().mutate_json_text(bases[static_cast<std::size_t>(i) % bases.size()]);
    c.run(text, "fuzz/scene.json", [&] { sim::parse_scene(text, "fuzz/scene.json", static_cast<std::uint64_t>(i % 3)); });
  }
  c.report();
}

// A run configuration with every section and every nested block.
json full_config() {
  json robot = {{"backend", "mujoco"}, {"control_rate_hz", 45}, {"physics_rate_hz", 1000}, {"initial_pose", "ready"},
                {"gravity_compensation", true}, {"max_tracking_error_rad", 0.1}, {"robot_ip", ""},
                {"realtime", {{"enabled", false}, {"watchdog_s", 0.05}, {"limit_margin", 0.9}, {"velocity_scale", 1.0},
                              {"interpolation", "ramp"}}},
                {"franka", {{"collision", {{"lower_torque_nm", {20, 20, 18, 18, 16, 14, 12}},
                                           {"upper_torque_nm", {40, 40, 36, 36, 32, 28, 24}},
                                           {"lower_force_n", {20, 20, 20, 25, 25, 25}},
                                           {"upper_force_n", {40, 40, 40, 50, 50, 50}}}},
                            {"load", {{"mass_kg", 0.3}, {"com_m", {0, 0, 0.05}}, {"inertia_kgm2", {1e-3, 0, 0, 0, 1e-3, 0, 0, 0, 1e-3}}}},
                            {"gripper", {{"speed_mps", 0.05}, {"grasp_force_n", 20}, {"epsilon_m", 0.005}}},
                            {"enforce_realtime", true}, {"libfranka_rate_limiter", false}}}};
  runner::PipelineSettings pipeline;
  pipeline.llm = llm::to_json(llm::LlmConfig{});
  return {{"robot", robot},
          {"filter", filter::to_json(filter::FilterSettings{})},
          {"teleop", {{"max_speed_m_s", 0.25}, {"lowpass_tau_s", 0.15}, {"noise_m_s", 0.03}, {"rotation_rate_rad_s", 0.6}}},
          {"episode", {{"steps", 1350}, {"operator", "teleop"}, {"adversarial_speed_m_s", 0.4}, {"log_steps", true}}},
          {"pipeline", runner::to_json(pipeline)}};
}

TEST(LoaderFuzz, RunConfigurationFiles) {
  ScratchDir tmp;
  const std::string path = tmp.file("run.json");
  const std::string base = full_config().dump(1);
  core::write_file_atomic(path, base);
  runner::EpisodeConfig probe;
  ASSERT_NO_THROW(runner::apply_config_file(path, probe)) << "the unmutated configuration must load";
  Campaign c("config", 0xc0f1);
  for (int i = 0; i < kConfigMutations; ++i) {
    const std::string text = c.mutator().mutate_json_text(base);
    write_text(path, text);
    c.run(text, path, [&] {
      runner::EpisodeConfig config;
      runner::apply_config_file(path, config);
      (void)runner::to_json(config).dump();   // what config.json would hold must be writable
    });
  }
  c.report();
}

TEST(LoaderFuzz, HeldObjectCatalogue) {
  const std::string base = core::read_text_file(sim::models_dir() + "/held_objects.json");
  std::vector<std::string> names;
  const json catalogue = json::parse(base);
  for (const auto& [name, value] : catalogue["objects"].items()) names.push_back(name);
  ASSERT_FALSE(names.empty());
  ScratchDir tmp;
  const DataDirOverride data(tmp.path());
  const std::string path = tmp.path() + "/models/held_objects.json";
  Campaign c("held objects", 0x4e1d);
  for (int i = 0; i < kCatalogueMutations; ++i) {
    const std::string text = c.mutator().mutate_json_text(base);
    write_text(path, text);
    const std::string& name = names[static_cast<std::size_t>(i) % names.size()];
    c.run(text, path, [&] {
      sim::list_held_objects();
      sim::load_held_object(name);
    });
  }
  c.report();
}

// A two-frame 64x48 dataset with every metadata file; the mutations touch one file at a time.
std::map<std::string, std::string> write_small_dataset(const fs::path& dir) {
  fs::create_directories(dir / "color");
  fs::create_directories(dir / "depth");
  fs::create_directories(dir / "seg");
  for (int i = 0; i < 2; ++i) {
    const std::string n = "00000" + std::to_string(i) + ".png";
    cv::imwrite((dir / "color" / n).string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(90, 90, 90)));
    cv::imwrite((dir / "depth" / n).string(), cv::Mat(48, 64, CV_16UC1, cv::Scalar(1200)));
    cv::imwrite((dir / "seg" / n).string(), cv::Mat(48, 64, CV_16UC1, cv::Scalar(1)));
  }
  std::map<std::string, std::string> files = {
      {"dataset.json", R"({"format":"semsafe-rgbd-1","scene":"books","scene_seed":1,"frames":2,"settings":{"width":64}})"},
      {"intrinsics.json", R"({"width":64,"height":48,"fx":60,"fy":60,"cx":32,"cy":24,"depth_scale":1000})"},
      {"objects.json", R"([{"instance_id":1,"name":"table","label":"table"},{"instance_id":2,"name":"books","label":"books"}])"},
      {"poses.txt", "# frame tx ty tz qx qy qz qw\n0 0.5 0 1 0 0 0 1\n1 0.5 0.1 1 0 0 0.0499792 0.9987503\n"},
      {"associations.txt", "0 color/000000.png depth/000000.png seg/000000.png\n1 color/000001.png depth/000001.png seg/000001.png\n"}};
  for (const auto& [name, text] : files) core::write_file_atomic((dir / name).string(), text);
  return files;
}

TEST(LoaderFuzz, DatasetMetadataFiles) {
  ScratchDir tmp;
  const fs::path dir = fs::path(tmp.path()) / "dataset";
  const auto files = write_small_dataset(dir);
  auto open_all = [&] {
    const auto ds = perception::RgbdDataset::open(dir.string());
    for (int i = 0; i < ds.num_frames(); ++i) ds.load_frame(i, true);
  };
  ASSERT_NO_THROW(open_all()) << "the unmutated dataset must load";
  std::vector<std::string> names;
  for (const auto& [name, text] : files) names.push_back(name);
  Campaign c("dataset", 0xda7a);
  for (int i = 0; i < kDatasetMutations; ++i) {
    const std::string& name = names[static_cast<std::size_t>(i) % names.size()];
    const std::string& base = files.at(name);
    const std::string text = name.size() > 4 && name.substr(name.size() - 4) == ".txt" ? c.mutator().mutate_lines(base)
                                                                                         : c.mutator().mutate_json_text(base);
    write_text((dir / name).string(), text);
    c.run(name + ": " + text, dir.string(), open_all);
    write_text((dir / name).string(), base);
  }
  c.report();
}

// Nesting far beyond what the mutations use (they stay cheap): the parsers must not recurse
// into a stack overflow anywhere a value is copied, checked or written back.
TEST(LoaderFuzz, VeryDeepNestingIsAnErrorOrLoadsButNeverOverflowsTheStack) {
  constexpr int kDepth = 200000;
  const std::string deep = std::string(kDepth, '[') + std::string(kDepth, ']');
  ScratchDir tmp;
  Campaign c("deep nesting", 1);
  for (const std::string& scene :
       {R"({"name":"t","objects":)" + deep + "}",
        R"({"name":"t","objects":[{"name":"a","label":"a","pos":[0,0,0],"parts":[{"type":"box","size":)" + deep + "}]}]}"})
    c.run(scene, "fuzz/deep.json", [&] { sim::parse_scene(scene, "fuzz/deep.json", 0); });
  {
    const DataDirOverride data(tmp.path());
    const std::string catalogue = R"({"objects":{"mug":{"parts":)" + deep + "}}}";
    write_text(tmp.file("models/held_objects.json"), catalogue);
    c.run(catalogue, tmp.file("models/held_objects.json"), [&] { sim::load_held_object("mug"); });
  }
  const fs::path dataset = fs::path(tmp.path()) / "dataset";
  write_small_dataset(dataset);
  const std::string meta = R"({"format":"semsafe-rgbd-1","frames":2,"settings":)" + deep + "}";
  write_text((dataset / "dataset.json").string(), meta);
  c.run(meta, dataset.string(), [&] { perception::RgbdDataset::open(dataset.string()); });
  // A run configuration with the deep nesting where `mark` put the placeholder "\x01".
  const auto run_deep_config = [&](const std::function<void(json&)>& mark) {
    json base = full_config();
    mark(base);
    std::string text = base.dump();
    text.replace(text.find("\"\\u0001\""), 8, deep);
    write_text(tmp.file("run.json"), text);
    c.run(text, tmp.file("run.json"), [&] {
      runner::EpisodeConfig config;
      runner::apply_config_file(tmp.file("run.json"), config);
      (void)runner::to_json(config).dump();
    });
  };
  for (const char* section : {"robot", "filter", "teleop", "episode", "pipeline"})
    run_deep_config([&](json& base) { base[section] = "\x01"; });
  run_deep_config([](json& base) { base["pipeline"]["llm"]["cache"] = "\x01"; });
  c.report();
}

// The answer parsers return a verdict rather than throw; the fuzz asks only that they never crash
// and never throw anything but a std::exception (llm/synth is not this test's to change).
TEST(LoaderFuzz, LlmAnswers) {
  llm::Query pair;
  pair.kind = llm::QueryKind::kPair;
  pair.held = "cup of water";
  pair.object = "laptop";
  llm::Query caution = pair;
  caution.kind = llm::QueryKind::kCaution;
  llm::Query pose = pair;
  pose.kind = llm::QueryKind::kPose;
  llm::Query full = pair;
  full.kind = llm::QueryKind::kFull;
  full.objects = {"laptop", "books"};
  const std::vector<std::pair<const llm::Query*, std::string>> bases = {
      {&pair, R"({"scene_object":"laptop","relation":"above","unsafe":true,"reason":"water over electronics"})"},
      {&caution, R"({"scene_object":"laptop","caution":true})"},
      {&pose, R"({"held_object":"cup of water","constrained_rotation":true})"},
      {&full, R"({"held_object":"cup of water","constrained_rotation":true,"objects":[)"
              R"({"scene_object":"laptop","unsafe_relations":["above","on top of"],"caution":true},)"
              R"({"scene_object":"books","unsafe_relations":[],"caution":false}]})"},
      {&pair, "```json\n{\"scene_object\":\"laptop\",\"relation\":\"above\",\"unsafe\":false}\n```"}};
  Mutator m(0x11a);
  int tried = 0, valid = 0, thrown = 0, multi_line_errors = 0;
  for (int i = 0; i < kAnswerMutations; ++i) {
    const auto& [query, base] = bases[static_cast<std::size_t>(i) % bases.size()];
    const std::string text = i % 2 ? m.mutate_json_text(base) : m.mutate_bytes(base);
    ++tried;
    try {
      std::string error;
      bool ok = false;
      if (query->kind == llm::QueryKind::kFull) {
        const auto a = llm::validate_full_answer(text, *query);
        ok = a.valid;
        error = a.error;
      } else {
        const auto a = llm::validate_binary_answer(text, *query);
        ok = a.valid;
        error = a.error;
      }
      valid += ok ? 1 : 0;
      if (!ok && error.find('\n') != std::string::npos) ++multi_line_errors;
    } catch (const std::exception&) {
      ++thrown;
    } catch (...) {
      ADD_FAILURE() << "answer mutation " << tried << " (" << m.last() << ") threw a non-std exception";
    }
  }
  for (const std::size_t depth : {1000u, 200000u}) {   // far deeper than the mutations go
    const std::string deep = R"({"scene_object":"laptop","relation":"above","unsafe":)" + std::string(depth, '[') +
                             std::string(depth, ']') + "}";
    ++tried;
    try {
      EXPECT_FALSE(llm::validate_binary_answer(deep, pair).valid);
      EXPECT_FALSE(llm::validate_full_answer(deep, full).valid);
    } catch (const std::exception&) {
      ++thrown;
    }
  }
  std::cout << "[ fuzz ] llm answers: " << tried << " mutations tried, " << valid << " valid, " << thrown
            << " threw a std::exception, " << multi_line_errors << " errors of several lines\n";
  RecordProperty("mutations", tried);
  RecordProperty("threw", thrown);
  RecordProperty("multi_line_errors", multi_line_errors);
}

}  // namespace
}  // namespace semsafe::fuzz
