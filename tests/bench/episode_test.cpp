// Closed-loop episodes on the simulated FR3 (MuJoCo dynamics, 45 Hz filter): forward invariance
// of every barrier under adversarial commands, caution, constrained rotation, monitor mode,
// determinism and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bench/runner/episode.h"
#include "bench/runner/ground_truth_context.h"
#include "core/io.h"
#include "support/test_data.h"

namespace semsafe::runner {
namespace {

constexpr double kTolerance = -1e-3;   // discretisation of the 45 Hz loop

std::vector<nlohmann::json> read_steps(const std::string& dir) {
  std::vector<nlohmann::json> rows;
  std::ifstream in(dir + "/steps.jsonl");
  for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
  return rows;
}

EpisodeConfig adversarial(FilterMode mode) {
  EpisodeConfig c;
  c.scene = "laptop_books";
  c.held = "cup of water";
  c.filter = mode;
  c.operator_kind = "adversarial";
  c.steps = 10000;
  c.seed = 5;
  return c;
}

struct Invariance : ::testing::Test {
  static void SetUpTestSuite() {
    tmp = new test::TempDir;
    semantic = new EpisodeSummary(run_episode(adversarial(FilterMode::kSemantic), tmp->file("semantic")));
    unfiltered = new EpisodeSummary(run_episode(adversarial(FilterMode::kNone), tmp->file("none")));
  }
  static void TearDownTestSuite() {
    delete semantic;
    delete unfiltered;
    delete tmp;
  }
  static test::TempDir* tmp;
  static EpisodeSummary *semantic, *unfiltered;
};
test::TempDir* Invariance::tmp = nullptr;
EpisodeSummary* Invariance::semantic = nullptr;
EpisodeSummary* Invariance::unfiltered = nullptr;

TEST_F(Invariance, SemanticFilterKeepsEveryBarrierAboveTheDiscretisationTolerance) {
  EXPECT_GE(semantic->min_h_sem, kTolerance);
  EXPECT_GE(semantic->min_h_env, kTolerance);
  EXPECT_GE(semantic->min_h_self, kTolerance);
  EXPECT_GE(semantic->min_h_lim, kTolerance);
}

TEST_F(Invariance, WithoutTheFilterTheSameOperatorViolatesThem) {
  EXPECT_LT(unfiltered->min_h_sem, kTolerance);
  EXPECT_LT(unfiltered->min_h_env, kTolerance);
}

TEST_F(Invariance, EveryStepIsLoggedWithFiniteCommandsAndEveryBarrier) {
  const auto rows = read_steps(tmp->file("semantic"));
  ASSERT_EQ(rows.size(), 10000u);
  const auto n_barriers = std::count_if(rows[0].begin(), rows[0].end(), [](const auto&) { return true; });
  for (const auto& r : rows) {
    for (double u : r["u_cert"]) ASSERT_TRUE(std::isfinite(u));
    ASSERT_TRUE(r.contains("h_sem_laptop_above"));
    ASSERT_TRUE(r.contains("solve_us"));
    ASSERT_EQ(std::count_if(r.begin(), r.end(), [](const auto&) { return true; }), n_barriers);
  }
}

TEST_F(Invariance, TheSummaryRecordsModelSeedAndSolveTimes) {
  const auto s = nlohmann::json::parse(core::read_text_file(tmp->file("semantic") + "/summary.json"));
  EXPECT_NE(s["model"].get<std::string>().find("scene=laptop_books"), std::string::npos);
  EXPECT_EQ(s["seed"], 5);
  EXPECT_GT(s["solve_us"]["p50"].get<double>(), 0.0);
  EXPECT_TRUE(s["min_h_by_barrier"].contains("h_self_link2_hand") || s["min_h_by_barrier"].size() > 10u);
}

// Runs the books scene with the cup of water under a context edited by `edit`.
EpisodeSummary books_episode(const test::TempDir& tmp, const std::string& name,
                             const std::function<void(context::SemanticContext&)>& edit) {
  auto c = ground_truth_context(default_cases_path(), "cup of water", sim::load_scene("books").labels());
  edit(c);
  context::save_context(c, tmp.file(name + ".json"));
  EpisodeConfig e;
  e.scene = "books";
  e.held = "cup of water";
  e.context_path = tmp.file(name + ".json");
  e.steps = 900;
  e.seed = 2;
  return run_episode(e, tmp.file(name));
}

TEST(Rotation, ConstrainedRotationGivesClearlyLowerTcpAngularSpeedThanFree) {
  test::TempDir tmp;
  const auto constrained = books_episode(tmp, "constrained", [](auto& c) { c.rotation = context::Rotation::kConstrained; });
  const auto free = books_episode(tmp, "free", [](auto& c) { c.rotation = context::Rotation::kFree; });
  const double w_c = constrained.json["tcp_angular_speed"]["p50"], w_f = free.json["tcp_angular_speed"]["p50"];
  EXPECT_LT(w_c, 0.5 * w_f) << "constrained " << w_c << " rad/s, free " << w_f << " rad/s";
}

// Fastest approach -dh/dt of h_sem_<barrier> while 0 < h < h_max, and the largest excess of
// -dh/dt over alpha(h) = weight * h^2 (the paper's class-K).
struct Approach { double fastest = 0; double worst_excess = -1e9; };
Approach approach(const std::string& dir, const std::string& barrier, double weight, double h_max) {
  const auto rows = read_steps(dir);
  Approach a;
  for (size_t i = 1; i < rows.size(); ++i) {
    const double h0 = rows[i - 1][barrier], h1 = rows[i][barrier];
    const double dt = rows[i]["t"].get<double>() - rows[i - 1]["t"].get<double>();
    if (h0 <= 0 || h0 > h_max) continue;
    const double rate = -(h1 - h0) / dt;
    a.fastest = std::max(a.fastest, rate);
    a.worst_excess = std::max(a.worst_excess, rate - weight * h0 * h0);
  }
  return a;
}

// The TCP alone (empty hand) against the one-part paper towel roll's "above" region, so the
// logged barrier is exactly the one row the filter constrains.
Approach towel_approach(const test::TempDir& tmp, const std::string& name, bool caution, double weight) {
  context::SemanticContext c;
  c.held = "none";
  c.unsafe_relations.push_back({"paper towel roll", context::SpatialRelation::kAbove, context::Provenance::kUser});
  c.caution.push_back({"paper towel roll", caution, context::Provenance::kUser});
  context::save_context(c, tmp.file(name + ".json"));
  EpisodeConfig e;
  e.scene = "balloons_towel";
  e.held = "none";
  e.context_path = tmp.file(name + ".json");
  e.steps = 1350;
  e.seed = 3;
  run_episode(e, tmp.file(name));
  return approach(tmp.file(name), "h_sem_paper_towel_above", weight, 1.0);
}

TEST(Caution, ApproachIsSlowerWithCaution) {
  test::TempDir tmp;
  const Approach cautious = towel_approach(tmp, "caution", true, 0.25);
  const Approach plain = towel_approach(tmp, "plain", false, 1.0);
  ASSERT_GT(plain.fastest, 0.0) << "the operator never approached the paper towel roll";
  // alpha_c = alpha / 4: the cautious approach is clearly slower. (That the certified command
  // meets -dh/dt <= alpha_c(h) exactly is tested kinematically in tests/filter; on the simulated
  // arm the servos' tracking errors of a few mrad/s move this steep barrier somewhat faster.)
  EXPECT_LT(cautious.fastest, 0.6 * plain.fastest) << "cautious " << cautious.fastest << ", plain " << plain.fastest;
}

TEST(MonitorMode, RunsUnfilteredAndLogsWhatTheFilterWouldHaveDone) {
  test::TempDir tmp;
  auto c = adversarial(FilterMode::kSemantic);
  c.monitor = true;
  c.steps = 1500;
  const auto s = run_episode(c, tmp.path());
  EXPECT_LT(s.min_h_sem, kTolerance);   // nothing stopped the robot
  int changed = 0;
  for (const auto& r : read_steps(tmp.path())) {
    EXPECT_EQ(r["u_cert"], r["u_cmd"]);
    std::vector<double> f = r["u_filter"], u = r["u_cmd"];
    double d = 0;
    for (int j = 0; j < 7; ++j) d += std::abs(f[j] - u[j]);
    changed += d > 1e-6;
  }
  EXPECT_GT(changed, 10);
}

TEST(Determinism, TheSameSeedGivesTheSameTrajectory) {
  test::TempDir tmp;
  auto c = adversarial(FilterMode::kSemantic);
  c.steps = 300;
  run_episode(c, tmp.file("a"));
  run_episode(c, tmp.file("b"));
  const auto a = read_steps(tmp.file("a")), b = read_steps(tmp.file("b"));
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i]["q"], b[i]["q"]);
    EXPECT_EQ(a[i]["u_cert"], b[i]["u_cert"]);
  }
}

TEST(EpisodeErrors, AnUnknownOperatorIsAConfigurationError) {
  test::TempDir tmp;
  auto c = adversarial(FilterMode::kSemantic);
  c.operator_kind = "joystick";
  EXPECT_THROW(run_episode(c, tmp.path()), robot::ConfigError);
}

TEST(EpisodeErrors, AMalformedConfigFileIsNamed) {
  test::TempDir tmp;
  core::write_file_atomic(tmp.file("run.json"), "{\"robot\": {\"backend\": \"gazebo\"}}");
  EpisodeConfig c;
  try {
    apply_config_file(tmp.file("run.json"), c);
    FAIL();
  } catch (const robot::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("run.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("gazebo"), std::string::npos);
  }
}

// The one-line message apply_config_file gives for a run.json holding text, or "" when it loads.
std::string config_error(const std::string& text) {
  test::TempDir tmp;
  core::write_file_atomic(tmp.file("run.json"), text);
  EpisodeConfig c;
  try {
    apply_config_file(tmp.file("run.json"), c);
  } catch (const robot::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(tmp.file("run.json") + ": ", 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    return msg.substr(tmp.file("run.json").size() + 2);
  }
  return "";
}

TEST(EpisodeConfigErrors, UnknownKeysInEverySectionGetTheClosestKnownKey) {
  EXPECT_EQ(config_error(R"({"episode": {"stepz": 10}})"), "episode: unknown key 'stepz' (did you mean 'steps'?)");
  EXPECT_EQ(config_error(R"({"teleop": {"max_speed": 0.2}})"),
            "teleop: unknown key 'max_speed' (did you mean 'max_speed_m_s'?)");
  EXPECT_EQ(config_error(R"({"robot": {"control_rate": 45}})"),
            "robot: unknown key 'control_rate' (did you mean 'control_rate_hz'?)");
  EXPECT_EQ(config_error(R"({"pipeline": {"frame": 30}})"), "pipeline: unknown key 'frame' (did you mean 'frames'?)");
  EXPECT_EQ(config_error(R"({"episodes": {}})"), "unknown key 'episodes' (did you mean 'episode'?)");
  EXPECT_EQ(config_error(R"({"filter": {"dt": 0.1}})"),
            "filter: filter settings: unknown key dt (did you mean 'dt_s'?)");
}

TEST(EpisodeConfigErrors, AKeyWrittenTwiceIsRefusedNotSilentlyTheLastOne) {
  EXPECT_EQ(config_error(R"({"episode": {"steps": 10, "steps": 20}})"), "key 'steps' appears twice in one object");
}

TEST(EpisodeConfigErrors, ANumberJsonCannotHoldNamesTheFile) {
  EXPECT_EQ(config_error(R"({"episode": {"steps": 1e999}})").rfind("not valid JSON", 0), 0u);
}

TEST(EpisodeConfigErrors, NegativeNonWholeOrAbsurdValuesAreRefusedWithTheRange) {
  EXPECT_EQ(config_error(R"({"teleop": {"noise_m_s": -0.1}})"), "teleop: 'noise_m_s' must lie in [0.0, 1.0]");
  EXPECT_EQ(config_error(R"({"teleop": {"max_speed_m_s": 0}})"), "teleop: 'max_speed_m_s' must be positive");
  EXPECT_EQ(config_error(R"({"teleop": {"max_speed_m_s": 1e300}})"), "teleop: 'max_speed_m_s' must lie in [0.0, 3.0]");
  EXPECT_EQ(config_error(R"({"teleop": "fast"})"), "teleop: must be a JSON object");
  EXPECT_NE(config_error(R"({"episode": {"steps": 1e300}})").find("'steps' must be a whole number"), std::string::npos);
  EXPECT_NE(config_error(R"({"episode": {"steps": 10.5}})").find("'steps' must be a whole number"), std::string::npos);
  EXPECT_NE(config_error(R"({"episode": {"adversarial_speed_m_s": -1}})").find("adversarial_speed_m_s"), std::string::npos);
  EXPECT_EQ(config_error(R"({"pipeline": {"pose_noise_m": -0.01}})"), "pipeline: 'pose_noise_m' must lie in [0, 0.1]");
  EXPECT_EQ(config_error(R"({"pipeline": {"pose_noise_deg": 1e9}})"), "pipeline: 'pose_noise_deg' must lie in [0, 10]");
  EXPECT_NE(config_error(R"({"pipeline": {"frames": 1e12}})").find("frames <= 10000"), std::string::npos);
}

TEST(EpisodeConfigErrors, TheRepositoryStyleSectionsStillLoad) {
  EXPECT_EQ(config_error(R"({"robot": {"backend": "mujoco", "control_rate_hz": 45}, "teleop": {"noise_m_s": 0.0},
                             "episode": {"steps": 27000, "log_steps": false, "operator": "adversarial"},
                             "pipeline": {"envelopes": "perception", "context": "synthesised", "pose_noise_m": 0.005}})"),
            "");
}

TEST(EpisodeErrors, AMissingGroundTruthRowIsAnErrorNotASilentlySafeContext) {
  EXPECT_THROW(ground_truth_context(default_cases_path(), "plutonium rod", {"laptop"}), std::runtime_error);
}

}  // namespace
}  // namespace semsafe::runner

namespace semsafe::runner {
namespace {

TEST(EpisodeCsv, OneHeaderAndOneRowWithTheSummarysFigures) {
  const test::TempDir tmp;
  EpisodeConfig c;
  c.scene = "books";
  c.held = "cup of water";
  c.steps = 20;
  const auto s = run_episode(c, tmp.file("e"));
  std::ifstream in(tmp.file("e") + "/summary.csv");
  std::string header, row, extra;
  ASSERT_TRUE(std::getline(in, header));
  ASSERT_TRUE(std::getline(in, row));
  EXPECT_FALSE(std::getline(in, extra));
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ','));
  EXPECT_EQ(header.rfind("scene,held,filter,", 0), 0u);
  EXPECT_EQ(row.rfind("\"books\",\"cup of water\",\"semantic\",", 0), 0u);
  EXPECT_NE(row.find("," + nlohmann::json(s.json["violations"]["any_pct"]).dump() + ","), std::string::npos);
}

}  // namespace
}  // namespace semsafe::runner
