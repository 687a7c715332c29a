// Fig. 4 (caution): the approach samples and level-crossing times of a barrier series, and a short
// closed loop in the books scene where the cautious filter approaches the cup's envelope more
// slowly and stays within alpha_c while the uncautious one exceeds it.
#include <gtest/gtest.h>

#include "bench/runner/benchmarks.h"
#include "bench/runner/reports.h"
#include "core/io.h"
#include "support/short_bench.h"
#include "support/test_data.h"

namespace semsafe::runner {
namespace {

TEST(Fig4Samples, KeepOnlyStepsTowardTheBoundaryWithPositiveHBelowHMax) {
  const BarrierSeries s{{0.0, 0.1, 0.2, 0.3, 0.4, 0.5}, {-0.5, 5.0, 2.0, 1.0, 1.5, 0.5}};
  const auto samples = approach_samples(s, 3.0);
  // k = 0 starts inside, k = 1 is beyond h_max, k = 3 moves away: only k = 2 and k = 4 remain.
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_DOUBLE_EQ(samples[0].h, 2.0);
  EXPECT_NEAR(samples[0].rate, 10.0, 1e-9);
  EXPECT_DOUBLE_EQ(samples[1].h, 1.5);
  EXPECT_NEAR(samples[1].rate, 10.0, 1e-9);
}

TEST(Fig4Samples, LevelCrossingTimeStartsAtTheFirstDownwardCrossing) {
  // Starts inside (h < 1), leaves, then comes back down through 2 at t = 3 and reaches 1 at t = 5.
  const BarrierSeries s{{0, 1, 2, 3, 4, 5}, {-0.5, 4.0, 3.0, 2.0, 1.5, 1.0}};
  EXPECT_DOUBLE_EQ(time_between_levels(s, 2.0, 1.0), 2.0);
  EXPECT_LT(time_between_levels(s, 2.0, 0.5), 0.0);   // never reaches 0.5
  EXPECT_DOUBLE_EQ(closest_approach(s, 2.0), 1.0);    // the start inside does not count
}

TEST(Fig4Report, CountsSamplesWithinAlphaCAndTheirRatio) {
  Fig4Settings st;
  st.alpha = filter::ClassK{filter::ClassKShape::kQuadratic, 1.0, 1.0};
  st.caution_weight = 0.25;
  // -dh/dt = 1 at h = 2 (alpha_c = 1) and at h = 1 (alpha_c = 0.25, ratio 4).
  const std::vector<Fig4Run> runs = {{"on", 0.25, {{0, 1, 2}, {2.0, 1.0, 0.0}}}};
  const auto r = fig4_report(runs, st);
  ASSERT_EQ(r["cases"].size(), 1u);
  EXPECT_EQ(r["cases"][0]["samples"], 2);
  EXPECT_DOUBLE_EQ(r["cases"][0]["share_within_alpha_c"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(r["cases"][0]["ratio_to_alpha_c_max"].get<double>(), 4.0);
}

// Two short episodes through the benchmark path: caution on and off, same seed and policy.
struct CautionClosedLoop : ::testing::Test {
  static void SetUpTestSuite() {
    bench = run_short_bench(run_fig4, R"({"benchmark":"fig4",
        "cases":[{"scene":"books","held":"cup of water","label":"caution_on","filter":{"caution_weight":0.25}},
                 {"scene":"books","held":"cup of water","label":"caution_off","filter":{"caution_weight":1.0}}],
        "seeds":[1],"filters":["semantic"],"teleop":{"noise_m_s":0.0},
        "episode":{"steps":420,"operator":"task:approach_books","log_steps":true}})",
                            "fig4.json").release();
  }
  static void TearDownTestSuite() { delete bench; }
  static const nlohmann::json& on() { return bench->report["cases"][0]; }
  static const nlohmann::json& off() { return bench->report["cases"][1]; }
  void SetUp() override { ASSERT_EQ(bench->outcome.status, 0) << bench->outcome.message; }
  static inline ShortBench* bench = nullptr;
};

TEST_F(CautionClosedLoop, ReportHasOneRecordPerCaseWithItsClassKWeight) {
  ASSERT_EQ(bench->report["cases"].size(), 2u);
  EXPECT_EQ(on()["label"], "caution_on");
  EXPECT_DOUBLE_EQ(on()["weight"].get<double>(), 0.25);
  EXPECT_EQ(off()["label"], "caution_off");
  EXPECT_DOUBLE_EQ(off()["weight"].get<double>(), 1.0);
  EXPECT_GT(on()["samples"].get<int>(), 20);
  EXPECT_GT(off()["samples"].get<int>(), 20);
}

TEST_F(CautionClosedLoop, CautionOnApproachesMoreSlowly) {
  ASSERT_TRUE(on()["time_h2_to_h1_s_mean"].is_number());
  ASSERT_TRUE(off()["time_h2_to_h1_s_mean"].is_number());
  EXPECT_GT(on()["time_h2_to_h1_s_mean"].get<double>(), 2.0 * off()["time_h2_to_h1_s_mean"].get<double>());
  EXPECT_GT(on()["closest_h_mean"].get<double>(), off()["closest_h_mean"].get<double>());
}

TEST_F(CautionClosedLoop, CautiousApproachStaysWithinAlphaCAndTheOtherExceedsIt) {
  EXPECT_GE(on()["share_within_alpha_c"].get<double>(), 0.9);
  EXPECT_LT(off()["share_within_alpha_c"].get<double>(), 0.5);
  EXPECT_GT(off()["ratio_to_alpha_c_max"].get<double>(), 2.0);
}

}  // namespace
}  // namespace semsafe::runner
