// The Table III analogue: records per filter from pick-and-place summaries (completions per hour,
// time in violation, the paper's numbers beside ours), and a short closed loop in which the
// unfiltered operator violates while the semantic filter never does.
#include <gtest/gtest.h>

#include "bench/runner/benchmarks.h"
#include "bench/runner/reports.h"
#include "core/io.h"
#include "support/short_bench.h"
#include "support/test_data.h"

namespace semsafe::runner {
namespace {

nlohmann::json summary(const std::string& filter, int steps, int completions, double any_pct) {
  return {{"filter", filter}, {"scene", "books"}, {"held", "cup of water"}, {"steps", steps},
          {"control_period_s", 0.02}, {"waypoints_reached", completions},
          {"violations", {{"any_pct", any_pct}, {"sem_pct", any_pct / 2}}}};
}

TEST(Table3Records, CompletionsPerHourPoolEpisodesOfOneFilter) {
  // Two 60 s episodes with 3 and 5 placements: 8 in 2 minutes = 240 per hour.
  const auto r = table3_records({summary("none", 3000, 3, 10.0), summary("semantic", 3000, 1, 0.0),
                                 summary("none", 3000, 5, 20.0)});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0]["filter"], "none");
  EXPECT_EQ(r[0]["episodes"], 2);
  EXPECT_EQ(r[0]["completions"], 8);
  EXPECT_NEAR(r[0]["completions_per_hour"].get<double>(), 240.0, 1e-9);
  EXPECT_NEAR(r[0]["violation_pct_mean"].get<double>(), 15.0, 1e-9);
  EXPECT_NEAR(r[1]["completions_per_hour"].get<double>(), 60.0, 1e-9);
}

TEST(Table3Records, CarryThePapersNumbersForWithAndWithoutTheFilter) {
  const auto r = table3_records({summary("none", 100, 0, 0), summary("semantic", 100, 0, 0), summary("geometric", 100, 0, 0)});
  EXPECT_EQ(r[0]["paper"]["completions_per_hour"], 120);
  EXPECT_DOUBLE_EQ(r[0]["paper"]["violation_pct"].get<double>(), 5.0);
  EXPECT_EQ(r[1]["paper"]["completions_per_hour"], 132);
  EXPECT_DOUBLE_EQ(r[1]["paper"]["violation_pct"].get<double>(), 0.0);
  EXPECT_FALSE(r[2].contains("paper"));   // the paper has no geometric-only study
  EXPECT_NE(table3_markdown(r).find("| 132 |"), std::string::npos);
}

struct PickPlaceClosedLoop : ::testing::Test {
  static void SetUpTestSuite() {
    bench = run_short_bench(run_table3, R"({"benchmark":"table3",
        "cases":[{"scene":"books","held":"cup of water","label":"pick_place",
                  "episode":{"operator":"task:pick_place_books"}}],
        "seeds":[1],"filters":["none","semantic"],
        "episode":{"steps":1100,"log_steps":false}})",
                            "table3.json").release();
  }
  static void TearDownTestSuite() { delete bench; }
  void SetUp() override { ASSERT_EQ(bench->outcome.status, 0) << bench->outcome.message; }
  static inline ShortBench* bench = nullptr;
};

TEST_F(PickPlaceClosedLoop, UnfilteredOperatorCompletesPlacementsAndViolates) {
  const auto& none = bench->report[0];
  ASSERT_EQ(none["filter"], "none");
  EXPECT_GE(none["completions"].get<int>(), 2);
  EXPECT_GT(none["violation_sem_pct_mean"].get<double>(), 1.0);
}

TEST_F(PickPlaceClosedLoop, SemanticFilterNeverViolatesTheGroundTruth) {
  const auto& semantic = bench->report[1];
  ASSERT_EQ(semantic["filter"], "semantic");
  EXPECT_DOUBLE_EQ(semantic["violation_pct_mean"].get<double>(), 0.0);
}

}  // namespace
}  // namespace semsafe::runner
