// An episode that starts inside the filter's own envelopes says so: the barrier and its h in the
// summary, a warning in the summary and on the first step of the log. (Invariance holds only from
// inside the safe set; such a start is the filter's push-out, not its failure, and must be visible.)
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "bench/runner/episode.h"
#include "core/io.h"
#include "support/test_data.h"

namespace semsafe::runner {
namespace {

// A table with a laptop right under the TCP of the `ready` pose (x 0.307 m, z 0.487 m): a cup of
// water held there is over the laptop, inside its "above" envelope, from the first step.
std::string laptop_under_the_tcp(const test::TempDir& tmp) {
  const nlohmann::json scene = {
      {"name", "laptop_under_tcp"},
      {"objects",
       {{{"name", "table"}, {"label", "table"}, {"support", true}, {"pos", {0.45, 0, 0}},
         {"parts", {{{"name", "top"}, {"type", "box"}, {"size", {0.6, 0.75, 0.02}}, {"pos", {0, 0, -0.02}},
                     {"collision", "top_plane"}}}}},
        {{"name", "laptop"}, {"label", "laptop"}, {"pos", {0.31, 0.0, 0.0}},
         {"parts", {{{"name", "base"}, {"type", "box"}, {"size", {0.15, 0.12, 0.01}}, {"pos", {0, 0, 0.01}}}}}}}}};
  const std::string path = tmp.file("laptop_under_tcp.json");
  std::ofstream(path) << scene.dump(1);
  return path;
}

TEST(EpisodeStart, AStartInsideTheFiltersEnvelopeIsReportedWithItsBarrierAndH) {
  test::TempDir tmp;
  EpisodeConfig e;
  e.scene = laptop_under_the_tcp(tmp);
  e.held = "cup of water";
  e.steps = 2;
  const auto s = run_episode(e, tmp.file("ep"));
  const auto& inside = s.json.at("start_inside_envelopes");
  ASSERT_FALSE(inside.empty());
  EXPECT_EQ(inside[0]["barrier"].get<std::string>().rfind("h_sem_laptop", 0), 0u) << inside.dump();
  EXPECT_LT(inside[0]["h"].get<double>(), 0.0);
  bool warned = false;
  for (const auto& w : s.json.at("warnings")) warned |= w.get<std::string>().find("starts inside") != std::string::npos;
  EXPECT_TRUE(warned) << s.json.at("warnings").dump();
  std::ifstream log(tmp.file("ep/steps.jsonl"));
  std::string first;
  std::getline(log, first);
  EXPECT_NE(first.find("starts inside the filter's own envelopes"), std::string::npos);
}

TEST(EpisodeStart, AStartOutsideEveryEnvelopeReportsNone) {
  test::TempDir tmp;
  EpisodeConfig e;
  e.scene = "laptop_books";
  e.held = "cup of water";
  e.steps = 2;
  const auto s = run_episode(e, tmp.file("ep"));
  EXPECT_TRUE(s.json.at("start_inside_envelopes").empty()) << s.json.at("start_inside_envelopes").dump();
}

}  // namespace
}  // namespace semsafe::runner
