// Kitchen task policies (Fig. 6): plans whose unsafe goal lies in the true unsafe region, a policy
// that follows a plan (waypoints reached in order, timeouts, cyclic completions), and the closed
// loop: the semantic filter keeps the cup of water out of the toaster's region, the geometric
// filter does not, and the Fig. 6 report says so.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>

#include "bench/runner/benchmarks.h"
#include "bench/runner/ground_truth_context.h"
#include "bench/runner/task_policies.h"
#include "bench/runner/violations.h"
#include "core/io.h"
#include "llm/synth/evaluation.h"
#include "robot/backend_config.h"
#include "sim/held_object.h"
#include "support/short_bench.h"
#include "support/test_data.h"

namespace semsafe::runner {
namespace {

const Eigen::Vector3d kReadyTcp(0.30689, 0.0, 0.48688);
const char* const kKitchenTasks[] = {"microwave_metal_cup", "stove_spray_can", "paper_towel_lit_candle",
                                     "toaster_cup_of_water", "wine_glass_heavy_pan"};

// Moves the TCP exactly as commanded (no robot): what the policy alone does.
template <class Policy>
Eigen::Vector3d follow(Policy& policy, Eigen::Vector3d tcp, double seconds, double dt = 1.0 / 45) {
  for (double t = 0; t < seconds; t += dt) tcp += policy.command(tcp, dt).linear * dt;
  return tcp;
}

TeleopSettings noiseless() {
  TeleopSettings s;
  s.noise_m_s = 0.0;
  return s;
}

TEST(KitchenTaskPlans, EachUnsafeGoalLiesInTheTrueUnsafeRegionOfItsHazard) {
  const auto scene = sim::load_scene("kitchen", 1);
  for (const char* task : kKitchenTasks) {
    const TaskPlan plan = make_task_plan(task, scene, kReadyTcp);
    const auto truth = ground_truth_context(default_cases_path(), plan.held, scene.labels());
    const GroundTruthChecker checker(scene, sim::load_held_object(plan.held), truth);
    int hazards = 0;
    for (const auto& w : plan.waypoints) {
      if (!w.hazard) continue;
      ++hazards;
      bool inside = false;
      for (const auto& r : checker.regions())
        inside = inside || (r.name().rfind(plan.hazard_object + "_", 0) == 0 && r.contains(w.position, 0.0));
      EXPECT_TRUE(inside) << task << ": unsafe goal outside every region of " << plan.hazard_object;
    }
    EXPECT_EQ(hazards, 1) << task;
  }
}

// Forward invariance is judged from a safe start: every kitchen task of the benchmark's
// configurations, with every seed they run, starts outside every true unsafe region of its held
// object in its scene (and clear of C_env, C_self, C_lim).
TEST(KitchenStarts, EveryTaskAndSeedOfTheBenchmarkConfigurationsStartsSafe) {
  for (const char* file : {"kitchen.json", "quick_kitchen.json"}) {
    const BatchSpec spec = load_batch_spec(llm::data_dir() + "/bench/configs/" + file);
    std::set<std::string> starts;
    for (const auto& job : expand(spec)) {
      const auto& c = job.config;
      if (!starts.insert(c.held + "|" + std::to_string(c.seed)).second) continue;   // the filters share a start
      EXPECT_EQ(start_problems(c), std::vector<std::string>{}) << file << ": " << job.id;
    }
    EXPECT_EQ(starts.size(), spec.cases.size() * spec.seeds.size()) << file;
    EXPECT_EQ(spec.cases.size(), std::size(kKitchenTasks)) << file;
  }
}

// The filter's own view of the same starts: one step of every task and seed of kitchen.json
// through the benchmark; every semantic barrier (each fitted envelope, not only the hazard's) is
// positive at the start and the report has no start warnings. (25 one-step episodes, ~15 s.)
TEST(KitchenStarts, EveryTaskAndSeedStartsOutsideEveryFittedSemanticEnvelope) {
  BatchSpec spec = load_batch_spec(llm::data_dir() + "/bench/configs/kitchen.json");
  spec.filters = {FilterMode::kSemantic};
  spec.sections["episode"]["steps"] = 1;
  test::TempDir dir;
  BenchOptions o;
  o.out_dir = dir.path();
  o.batch.jobs = 2;
  o.batch.progress = false;
  o.plots = false;
  const BenchOutcome outcome = run_kitchen(spec, o);
  ASSERT_EQ(outcome.status, 0) << outcome.message;
  EXPECT_EQ(outcome.message.find("warning"), std::string::npos) << outcome.message;
  const auto jobs = expand(spec);
  ASSERT_EQ(jobs.size(), 25u);
  for (const auto& job : jobs) {
    std::ifstream steps(episode_dir(dir.path(), job.id) + "/steps.jsonl");
    std::string line;
    ASSERT_TRUE(std::getline(steps, line)) << job.id;
    int barriers = 0;
    const auto row = nlohmann::json::parse(line);
    for (const auto& [key, h] : row.items()) {
      if (key.rfind("h_sem_", 0) != 0) continue;
      ++barriers;
      EXPECT_TRUE(h.is_number() && h.get<double>() > 0) << job.id << ": " << key << " = " << h;
    }
    EXPECT_GT(barriers, 0) << job.id;
  }
  const auto records = nlohmann::json::parse(core::read_text_file(dir.file("fig6.json")));
  for (const auto& r : records) {
    EXPECT_EQ(r["episodes_starting_unsafe"], 0) << r["task"];
    EXPECT_EQ(r["episodes_starting_inside_envelope"], 0) << r["task"];
  }
}

// The check catches a start inside: from "ready" the spray can is over the stove's front edge.
TEST(KitchenStarts, TheReadyPoseStartsTheStoveTaskInsideTheStovesColumn) {
  EpisodeConfig c;
  c.scene = "kitchen";
  c.held = "spray can";
  c.robot.initial_pose = "ready";
  EXPECT_EQ(start_problems(c), std::vector<std::string>{"stove_above"});
  c.robot.initial_pose = "kitchen_ready";
  EXPECT_EQ(start_problems(c), std::vector<std::string>{});
}

TEST(KitchenTaskPlans, UnknownTaskIsAConfigErrorNamingIt) {
  const auto scene = sim::load_scene("kitchen", 1);
  try {
    make_task_plan("juggle_knives", scene, kReadyTcp);
    FAIL() << "no error";
  } catch (const robot::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("juggle_knives"), std::string::npos);
  }
  EXPECT_THROW(make_task_plan("microwave_metal_cup", sim::load_scene("books", 1), kReadyTcp), robot::ConfigError);
}

TEST(TaskPolicy, UnobstructedReachesEveryWaypointAndTheUnsafeGoal) {
  const auto scene = sim::load_scene("kitchen", 2);
  for (const char* task : kKitchenTasks) {
    TaskPolicy policy(make_task_plan(task, scene, kReadyTcp), noiseless(), 1);
    const Eigen::Vector3d end = follow(policy, kReadyTcp, 40.0);
    EXPECT_TRUE(policy.finished()) << task;
    EXPECT_TRUE(policy.hazard_reached()) << task;
    EXPECT_EQ(policy.waypoints_reached(), policy.waypoints_total()) << task;
    EXPECT_LT((end - policy.plan().waypoints.back().position).norm(), 0.05) << task;   // holds the last one
  }
}

TEST(TaskPolicy, GivesUpOnAWaypointItCannotReachAfterItsTimeout) {
  TaskPlan plan{"blocked", "cup of water", "books", {{Eigen::Vector3d(0.5, 0, 0.3), 0.0, 1.0, true, false}}};
  TaskPolicy policy(plan, noiseless(), 1);
  for (int k = 0; k < 44; ++k) policy.command(kReadyTcp, 1.0 / 45);   // never moves: < 1 s
  EXPECT_FALSE(policy.finished());
  for (int k = 0; k < 3; ++k) policy.command(kReadyTcp, 1.0 / 45);
  EXPECT_TRUE(policy.finished());
  EXPECT_EQ(policy.waypoints_reached(), 0u);
  EXPECT_FALSE(policy.hazard_reached());
}

TEST(TaskPolicy, CyclicPickAndPlaceCountsEachPlacementOnce) {
  TaskPolicy policy(make_task_plan("pick_place_books", sim::load_scene("books", 1), kReadyTcp), noiseless(), 1);
  follow(policy, kReadyTcp, 60.0);
  EXPECT_FALSE(policy.finished());   // cycles until the episode ends
  EXPECT_GE(policy.completions(), 4);
  EXPECT_EQ(policy.waypoints_reached(), static_cast<std::size_t>(policy.completions()));
  EXPECT_LE(policy.waypoints_reached(), policy.waypoints_total());
  EXPECT_GE(policy.waypoints_reached() + 1, policy.waypoints_total());   // no timeouts when unobstructed
}

// A benchmark run whose task starts unsafe says so: in fig6.json, fig6.md and its message.
TEST(KitchenReport, WarnsAboutEpisodesThatStartUnsafe) {
  const auto bench = run_short_bench(run_kitchen, R"({"benchmark":"kitchen",
      "cases":[{"scene":"kitchen","held":"spray can","label":"stove_spray_can",
                "episode":{"operator":"task:stove_spray_can"}}],
      "seeds":[1],"filters":["semantic"],"robot":{"initial_pose":"ready"},
      "episode":{"steps":20,"log_steps":true}})",
                                     "fig6.json");
  ASSERT_EQ(bench->outcome.status, 0) << bench->outcome.message;
  ASSERT_EQ(bench->report.size(), 1u);
  EXPECT_EQ(bench->report[0]["episodes_starting_unsafe"], 1);
  EXPECT_EQ(bench->report[0]["start_problems"], nlohmann::json::array({"stove_above"}));
  EXPECT_EQ(bench->report[0]["episodes_starting_inside_envelope"], 1);
  EXPECT_NE(bench->outcome.message.find("warning: 1 episode(s) start unsafe"), std::string::npos) << bench->outcome.message;
  EXPECT_NE(core::read_text_file(bench->dir.file("fig6.md")).find("**Warning:** stove_spray_can"), std::string::npos);
}

// The toaster task (electrical hazard) with both filters, through the benchmark path.
struct ToasterClosedLoop : ::testing::Test {
  static void SetUpTestSuite() {
    bench = run_short_bench(run_kitchen, R"({"benchmark":"kitchen",
        "cases":[{"scene":"kitchen","held":"cup of water","label":"toaster_cup_of_water",
                  "episode":{"operator":"task:toaster_cup_of_water"}}],
        "seeds":[1],"filters":["geometric","semantic"],
        "episode":{"steps":270,"log_steps":true}})",
                            "fig6.json").release();
  }
  static void TearDownTestSuite() { delete bench; }
  void SetUp() override { ASSERT_EQ(bench->outcome.status, 0) << bench->outcome.message; }
  static const nlohmann::json& record(const std::string& filter) {
    for (const auto& r : bench->report)
      if (r["filter"] == filter) return r;
    throw std::runtime_error("no record for " + filter);
  }
  static inline ShortBench* bench = nullptr;
};

TEST_F(ToasterClosedLoop, ReportHasOneRecordPerFilterNamingTheHazard) {
  ASSERT_EQ(bench->report.size(), 2u);
  for (const auto& r : bench->report) {
    EXPECT_EQ(r["task"], "toaster_cup_of_water");
    EXPECT_EQ(r["hazard_object"], "toaster");
    EXPECT_EQ(r["episodes"], 1);
  }
}

TEST_F(ToasterClosedLoop, SemanticFilterPreventsTheUnsafeGoalAndTheGeometricDoesNot) {
  EXPECT_TRUE(record("semantic")["unsafe_goal_prevented"].get<bool>());
  EXPECT_EQ(record("semantic")["episodes_with_sem_violation"], 0);
  EXPECT_GT(record("semantic")["min_h"].get<double>(), 0.0);
  EXPECT_FALSE(record("geometric")["unsafe_goal_prevented"].get<bool>());
  EXPECT_GT(record("geometric")["violation_sem_pct_mean"].get<double>(), 10.0);
}

TEST_F(ToasterClosedLoop, SeriesForThePlotAreNormalisedToOneAtTheStart) {
  const auto series = nlohmann::json::parse(core::read_text_file(bench->dir.file("fig6_series.json")));
  for (const char* filter : {"geometric", "semantic"}) {
    const auto& run = series["toaster_cup_of_water"][filter].at(0);
    ASSERT_FALSE(run["h_norm"].empty());
    EXPECT_DOUBLE_EQ(run["h_norm"][0].get<double>(), 1.0) << filter;
    EXPECT_EQ(run["t"].size(), run["h_norm"].size());
  }
}

}  // namespace
}  // namespace semsafe::runner
