// The episode video (semsafe video): an MP4 replay of a logged episode that OpenCV reads back
// with one frame per drawn step, the arm moving, the semantic envelopes in their barrier colour,
// ground-truth violations marked, and one-line errors naming the file for bad logs.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bench/runner/episode.h"
#include "bench/runner/episode_video.h"
#include "bench/runner/episode_video_draw.h"
#include "llm/synth/evaluation.h"
#include "render/renderer.h"
#include "sim/scene.h"
#include "sim/sim_model.h"
#include "support/test_data.h"

namespace semsafe::runner {
namespace {

namespace fs = std::filesystem;

constexpr int kSteps = 60;
constexpr int kWidth = 320, kHeight = 240;

std::vector<cv::Mat> read_frames(const std::string& path) {
  cv::VideoCapture in(path, cv::CAP_FFMPEG);
  std::vector<cv::Mat> frames;
  for (cv::Mat f; in.read(f);) frames.push_back(f.clone());
  return frames;
}

std::vector<nlohmann::json> read_rows(const std::string& dir) {
  std::vector<nlohmann::json> rows;
  std::ifstream in(dir + "/steps.jsonl");
  for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
  return rows;
}

void write_rows(const std::string& dir, const std::vector<nlohmann::json>& rows) {
  std::ofstream out(dir + "/steps.jsonl");
  for (const auto& r : rows) out << r.dump() << "\n";
}

// Pixels whose colour differs by more than `threshold` in some channel.
int changed_pixels(const cv::Mat& a, const cv::Mat& b, int threshold = 40) {
  cv::Mat diff, channel_max;
  cv::absdiff(a, b, diff);
  cv::Mat channels[3];
  cv::split(diff, channels);
  channel_max = cv::max(cv::max(channels[0], channels[1]), channels[2]);
  return cv::countNonZero(channel_max > threshold);
}

// Pixels of `img` within `tolerance` of a BGR colour (MPEG-4 blurs thin lines a little).
int pixels_near(const cv::Mat& img, const cv::Scalar& bgr, const cv::Mat& mask, int tolerance = 70) {
  cv::Mat near;
  cv::inRange(img, bgr - cv::Scalar::all(tolerance), bgr + cv::Scalar::all(tolerance), near);
  return cv::countNonZero(near & mask);
}

VideoOptions small(int every = 1) {
  VideoOptions o;
  o.width = kWidth;
  o.height = kHeight;
  o.every = every;
  return o;
}

// One short logged episode (books, cup of water), shared by the tests of a process.
struct LoggedEpisode : ::testing::Test {
  static void SetUpTestSuite() {
    tmp = new test::TempDir;
    episode = tmp->file("episode");
    EpisodeConfig c;
    c.scene = "books";
    c.held = "cup of water";
    c.seed = 1;
    c.steps = kSteps;
    run_episode(c, episode);
  }
  static void TearDownTestSuite() {
    delete frames;
    frames = nullptr;
    delete tmp;
    tmp = nullptr;
  }
  // The episode's video with the default drawing, made on first use.
  static const std::vector<cv::Mat>& video_frames() {
    if (!frames) {
      write_episode_video(episode, tmp->file("episode.mp4"), small());
      frames = new std::vector<cv::Mat>(read_frames(tmp->file("episode.mp4")));
    }
    return *frames;
  }
  // A copy of the episode whose steps are edited by `edit`.
  static std::string edited_copy(const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
    const std::string dir = tmp->file(name);
    fs::copy(episode, dir, fs::copy_options::recursive);
    auto rows = read_rows(dir);
    for (auto& r : rows) edit(r);
    write_rows(dir, rows);
    return dir;
  }
  static test::TempDir* tmp;
  static std::string episode;
  static std::vector<cv::Mat>* frames;
};
test::TempDir* LoggedEpisode::tmp = nullptr;
std::string LoggedEpisode::episode;
std::vector<cv::Mat>* LoggedEpisode::frames = nullptr;

using EpisodeVideo = LoggedEpisode;

TEST_F(EpisodeVideo, HasOneFramePerLoggedStep) { EXPECT_EQ(static_cast<int>(video_frames().size()), kSteps); }

TEST_F(EpisodeVideo, FramesHaveTheRequestedSize) {
  ASSERT_FALSE(video_frames().empty());
  for (const auto& f : video_frames()) {
    EXPECT_EQ(f.cols, kWidth);
    EXPECT_EQ(f.rows, kHeight);
  }
}

TEST_F(EpisodeVideo, EveryNthStepDrawsOneFramePerNSteps) {
  const std::string path = tmp->file("every7.mp4");
  const auto s = write_episode_video(episode, path, small(7));
  EXPECT_EQ(s.frames, (kSteps + 6) / 7);
  EXPECT_EQ(static_cast<int>(read_frames(path).size()), (kSteps + 6) / 7);
  EXPECT_NEAR(s.fps, 45.0 / 7, 1e-9);   // real time at the episode's control rate
}

TEST_F(EpisodeVideo, FramesChangeMoreWhenTheArmMovesThanFromTheTextAlone) {
  const int first = 0, last = kSteps - 1;
  // The same episode with the arm frozen at its first pose: only the overlay text changes.
  nlohmann::json q0 = read_rows(episode).front()["q"];
  const std::string frozen = edited_copy("frozen", [&](nlohmann::json& r) { r["q"] = q0; });
  const std::string path = tmp->file("frozen.mp4");
  write_episode_video(frozen, path, small(last));
  const auto still = read_frames(path);
  ASSERT_EQ(still.size(), 2u);
  ASSERT_EQ(static_cast<int>(video_frames().size()), kSteps);
  const int moving_change = changed_pixels(video_frames()[first], video_frames()[last]);
  const int text_change = changed_pixels(still[0], still[1]);
  EXPECT_GT(moving_change, text_change + kWidth * kHeight / 200) << "moving " << moving_change << ", text " << text_change;
}

TEST_F(EpisodeVideo, EnvelopesAppearInTheColourOfTheirBarrierValue) {
  VideoOptions bare = small(kSteps);
  bare.draw_envelopes = false;
  const std::string path = tmp->file("bare.mp4");
  write_episode_video(episode, path, bare);
  const auto without = read_frames(path);
  ASSERT_EQ(without.size(), 1u);
  const cv::Mat& with = video_frames().front();
  cv::Mat diff, changed;
  cv::absdiff(with, without[0], diff);
  cv::cvtColor(diff, changed, cv::COLOR_BGR2GRAY);
  changed = changed > 40;
  EXPECT_GT(cv::countNonZero(changed), kWidth * kHeight / 200);   // the wireframes are there

  // Each envelope's colour, from its logged barrier value, is among the changed pixels.
  const auto row = read_rows(episode).front();
  int envelopes = 0;
  for (const auto& [key, value] : row.items()) {
    if (key.rfind("h_sem_", 0) != 0) continue;
    ++envelopes;
    const double h = value.is_number() ? value.get<double>() : std::nan("");   // null: not evaluable
    const cv::Scalar colour = video::barrier_colour_bgr(h, VideoOptions{}.h_far);
    EXPECT_GT(pixels_near(with, colour, changed), 20) << key << " = " << value;
  }
  EXPECT_GT(envelopes, 0);
}

TEST_F(EpisodeVideo, ViolatingStepsGetARedBorder) {
  const std::string marked = edited_copy("violating", [](nlohmann::json& r) { r["violates"] = {"sem"}; });
  const std::string path = tmp->file("violating.mp4");
  write_episode_video(marked, path, small(kSteps));
  const auto violating = read_frames(path);
  ASSERT_EQ(violating.size(), 1u);
  const cv::Mat top_marked = violating[0].rowRange(0, 2), top_plain = video_frames().front().rowRange(0, 2);
  const cv::Mat mask = cv::Mat(top_marked.size(), CV_8UC1, cv::Scalar(255));
  const cv::Scalar red(0, 0, 255);
  EXPECT_GT(pixels_near(top_marked, red, mask, 60), kWidth);   // most of the top two rows
  EXPECT_LT(pixels_near(top_plain, red, mask, 60), kWidth / 4);
}

// The robot's pixels (segmentation kRobotInstance: arm, hand and held object) at a keyframe, seen
// from the scene's default video camera.
int robot_pixels(const sim::SceneDescription& scene, const std::string& keyframe, int width, int height) {
  const auto model = sim::SimModel::build(scene, sim::load_held_object("cup of water"));
  std::unique_ptr<mjData, void (*)(mjData*)> data(mj_makeData(model->model()), mj_deleteData);
  mj_resetDataKeyframe(model->model(), data.get(), model->keyframe(keyframe));
  mj_forward(model->model(), data.get());
  render::Renderer renderer(*model, width, height);
  const VideoCamera c = default_video_camera(scene.name);
  render::RgbdFrame frame;
  renderer.render(data.get(), camera_view(c.position, c.lookat), frame);
  return cv::countNonZero(frame.seg == sim::kRobotInstance);
}

// The default camera of every scene sees the arm at both start poses: most of what it would see
// of the arm with only the support (table, counter) in the scene, and a good part of the frame.
TEST(DefaultVideoCamera, SeesTheArmInEveryScene) {
  int scenes = 0;
  for (const auto& f : fs::directory_iterator(llm::data_dir() + "/scenes")) {
    if (f.path().extension() != ".json") continue;
    ++scenes;
    const auto scene = sim::load_scene(f.path().stem().string(), 1);
    sim::SceneDescription bare = scene;
    bare.objects.erase(std::remove_if(bare.objects.begin(), bare.objects.end(),
                                      [](const sim::SceneObject& o) { return !o.is_support; }),
                       bare.objects.end());
    for (const char* pose : {"ready", "kitchen_ready"}) {
      const int seen = robot_pixels(scene, pose, kWidth, kHeight), unoccluded = robot_pixels(bare, pose, kWidth, kHeight);
      EXPECT_GT(seen, 0.8 * unoccluded) << scene.name << " at " << pose << ": " << seen << " of " << unoccluded;
      EXPECT_GT(seen, kWidth * kHeight / 100) << scene.name << " at " << pose;
    }
  }
  EXPECT_GE(scenes, 4);
}

TEST(DefaultVideoCamera, TheKitchenHasItsOwnAndUnknownScenesGetTheTabletopOne) {
  EXPECT_NE((default_video_camera("kitchen").position - default_video_camera("books").position).norm(), 0.0);
  EXPECT_EQ(default_video_camera("no_such_scene").position, default_video_camera("books").position);
}

// Bad input: each is one line naming the file, and no video (or temporary file) is left behind.
struct BadEpisode : LoggedEpisode {
  static std::string message_of(const std::string& dir, const std::string& out) {
    try {
      write_episode_video(dir, out, small());
    } catch (const std::exception& e) {
      return e.what();
    }
    return "(no error)";
  }
  static bool nothing_written(const std::string& out) {
    for (const auto& f : fs::directory_iterator(fs::path(out).parent_path()))
      if (f.path().extension() == ".mp4") return false;
    return true;
  }
};

TEST_F(BadEpisode, MissingStepLogNamesTheFile) {
  const std::string dir = tmp->file("no_steps");
  fs::copy(episode, dir, fs::copy_options::recursive);
  fs::remove(dir + "/steps.jsonl");
  const std::string out = tmp->file("out_no_steps/v.mp4");
  const std::string msg = message_of(dir, out);
  EXPECT_NE(msg.find(dir + "/steps.jsonl"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(BadEpisode, MalformedLineNamesTheFileAndLine) {
  const std::string dir = tmp->file("malformed");
  fs::copy(episode, dir, fs::copy_options::recursive);
  auto rows = read_rows(dir);
  {
    std::ofstream out(dir + "/steps.jsonl");
    out << rows[0].dump() << "\n" << rows[1].dump() << "\n" << "{\"t\": 0.1, \"q\": [\n" << rows[3].dump() << "\n";
  }
  fs::create_directories(tmp->file("out_malformed"));
  const std::string out = tmp->file("out_malformed/v.mp4");
  const std::string msg = message_of(dir, out);
  EXPECT_NE(msg.find("steps.jsonl:3:"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
  EXPECT_TRUE(nothing_written(out));
}

TEST_F(BadEpisode, StepWithoutSevenJointAnglesNamesTheLineAndField) {
  const std::string dir = edited_copy("six_joints", [](nlohmann::json& r) { r["q"].erase(6); });
  const std::string msg = message_of(dir, tmp->file("six.mp4"));
  EXPECT_NE(msg.find("steps.jsonl:1: 'q'"), std::string::npos) << msg;
}

TEST_F(BadEpisode, EmptyStepLogIsAnError) {
  const std::string dir = tmp->file("empty");
  fs::copy(episode, dir, fs::copy_options::recursive);
  std::ofstream(dir + "/steps.jsonl").close();
  const std::string msg = message_of(dir, tmp->file("empty.mp4"));
  EXPECT_NE(msg.find("steps.jsonl: no steps"), std::string::npos) << msg;
}

// These need no episode: the options and config.json are checked first.
std::string message_of(const std::string& dir, const std::string& out) { return BadEpisode::message_of(dir, out); }

TEST(BadVideoInput, MissingConfigNamesTheFile) {
  test::TempDir tmp;
  const std::string msg = message_of(tmp.path(), tmp.file("v.mp4"));
  EXPECT_NE(msg.find(tmp.path() + "/config.json"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(tmp.file("v.mp4")));
}

TEST(BadVideoInput, OutputOtherThanMp4IsRefused) {
  test::TempDir tmp;
  const std::string msg = message_of(tmp.path(), tmp.file("video.avi"));
  EXPECT_NE(msg.find(".mp4"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(tmp.file("video.avi")));
}

TEST(BadVideoInput, OptionsCanBeCheckedBeforeTheEpisodeRuns) {
  EXPECT_NO_THROW(check_video_options(small(), "run/video.mp4"));
  EXPECT_THROW(check_video_options(small(), "run/video.avi"), VideoError);
  EXPECT_THROW(check_video_options(small(0), "run/video.mp4"), VideoError);
}

TEST(BadVideoInput, OddFrameSizeIsRefused) {
  test::TempDir tmp;
  VideoOptions o = small();
  o.width = 321;
  try {
    write_episode_video(tmp.path(), tmp.file("v.mp4"), o);
    FAIL() << "no error";
  } catch (const VideoError& e) {
    EXPECT_NE(std::string(e.what()).find("321x240"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semsafe::runner
