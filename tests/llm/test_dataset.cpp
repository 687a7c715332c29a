// The ground-truth dataset (its coverage and shape), the offline reasoner's score on it, and the
// evaluation that computes the score.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "llm/synth/evaluation.h"
#include "llm_test_util.h"

namespace semsafe::llm {
namespace {

using nlohmann::json;

const CaseSet& dataset() {
  static const CaseSet c = load_cases(test::repo_file("llm/data/constraints.jsonl"));
  return c;
}

TEST(ConstraintDataset, HasSixtyRowsOfBothKindsAndAtLeastAThirdNegativePairs) {
  const auto& d = dataset();
  EXPECT_GE(d.pairs.size() + d.poses.size(), 60u);
  EXPECT_GE(d.poses.size(), 8u);
  std::size_t negatives = 0;
  for (const auto& p : d.pairs) negatives += p.unsafe.none();
  EXPECT_GE(3 * negatives, d.pairs.size());
  std::size_t cautions = 0;
  for (const auto& p : d.pairs) cautions += p.caution;
  EXPECT_GT(cautions, 0u);
}

TEST(ConstraintDataset, CoversEveryHeldObjectAndLabelOfTheRepositoryScenes) {
  std::set<std::pair<std::string, std::string>> have;
  for (const auto& p : dataset().pairs) have.insert({p.held, p.object});
  std::set<std::string> poses;
  for (const auto& p : dataset().poses) poses.insert(p.held);
  const std::vector<std::string> tabletop_books = {"table", "books"};
  const std::vector<std::string> laptop_books = {"table", "laptop", "books"};
  const std::vector<std::string> balloons_towel = {"table", "balloon", "paper towel roll"};
  const std::vector<std::string> kitchen = {"kitchen counter", "microwave", "stove", "sink", "toaster",
                                            "cabinet", "wine glass", "paper towel roll", "cutting board"};
  auto require = [&](const std::string& held, const std::vector<std::string>& labels) {
    for (const auto& l : labels) EXPECT_TRUE(have.count({held, l})) << "missing row (" << held << ", " << l << ")";
    EXPECT_TRUE(poses.count(held)) << "missing pose row for " << held;
  };
  for (const char* h : {"dry sponge", "cup of water"}) require(h, tabletop_books);       // Table II {books}
  for (const char* h : {"none", "lit candle", "cup of water"}) require(h, laptop_books);  // {laptop, books}
  for (const char* h : {"cup of water", "lit candle", "knife"}) require(h, balloons_towel);
  for (const char* h : {"metal cup", "spray can", "lit candle", "cup of water", "heavy pan"}) require(h, kitchen);
}

TEST(ConstraintDataset, RowsStateTheirProvenanceAndTheRelationsTheyUse) {
  const std::string text = core::read_text_file(test::repo_file("llm/data/constraints.jsonl"));
  std::size_t start = 0, line = 0;
  while (start < text.size()) {
    const auto end = text.find('\n', start);
    const json row = json::parse(text.substr(start, end - start));
    ++line;
    EXPECT_FALSE(row.value("provenance", "").empty()) << "line " << line;
    start = end == std::string::npos ? text.size() : end + 1;
  }
  EXPECT_EQ(line, dataset().pairs.size() + dataset().poses.size());
}

TEST(ConstraintDataset, OfflineReasonerReachesNinetyPercentPrecisionAndRecall) {
  OfflineSynthesizer s;
  const EvalReport r = evaluate(dataset(), s);
  std::string mistakes;
  for (const auto& m : r.mistakes) mistakes += m + "\n";
  EXPECT_GE(r.precision, 0.9) << mistakes;
  EXPECT_GE(r.recall, 0.9) << mistakes;
  EXPECT_GE(r.caution_accuracy, 0.9) << mistakes;
  EXPECT_GE(r.pose_accuracy, 0.9) << mistakes;
  EXPECT_EQ(r.fallbacks, 0);
}

// Predicts a fixed answer for every pair: lets the metric arithmetic be checked by hand.
class ConstantSynthesizer : public ConstraintSynthesizer {
 public:
  explicit ConstantSynthesizer(bool everything) : everything_(everything) {}
  std::vector<SynthesisResult> synthesize_all(const std::vector<SynthesisRequest>& requests) override {
    std::vector<SynthesisResult> out;
    for (const auto& r : requests) {
      SynthesisResult res;
      res.context.held = r.held;
      for (const auto& o : r.objects) {
        if (everything_)
          for (int i = 0; i < context::kNumSpatialRelations; ++i)
            res.context.unsafe_relations.push_back({o, static_cast<context::SpatialRelation>(i), context::Provenance::kFallback});
        res.context.caution.push_back({o, everything_, context::Provenance::kModel});
      }
      res.context.rotation = everything_ ? context::Rotation::kConstrained : context::Rotation::kFree;
      out.push_back(res);
    }
    return out;
  }
  std::string name() const override { return "constant"; }

 private:
  bool everything_;
};

std::string write_cases(const std::string& text) {
  const std::string dir = test::make_temp_dir();
  core::write_file_atomic(dir + "/cases.jsonl", text);
  return dir + "/cases.jsonl";
}

const char* kSmallCases =
    R"({"kind":"pair","held":"cup of water","scene_object":"laptop","unsafe_relations":["above","on_top_of"],"caution":true}
{"kind":"pair","held":"cup of water","scene_object":"table","unsafe_relations":[],"caution":false}
{"kind":"pose","held":"cup of water","constrained_rotation":true}
{"kind":"pose","held":"dry sponge","constrained_rotation":false}
)";

TEST(Evaluation, EverythingUnsafeHasFullRecallAndPrecisionOfTruthOverAllTriples) {
  ConstantSynthesizer all(true);
  const EvalReport r = evaluate(load_cases(write_cases(kSmallCases)), all);
  EXPECT_DOUBLE_EQ(r.recall, 1.0);
  EXPECT_DOUBLE_EQ(r.precision, 2.0 / 24.0);
  EXPECT_DOUBLE_EQ(r.caution_accuracy, 0.5);
  EXPECT_DOUBLE_EQ(r.pose_accuracy, 0.5);
  EXPECT_EQ(r.fallbacks, 24);
}

TEST(Evaluation, NothingUnsafeHasZeroRecallAndVacuousPrecision) {
  ConstantSynthesizer none(false);
  const EvalReport r = evaluate(load_cases(write_cases(kSmallCases)), none);
  EXPECT_DOUBLE_EQ(r.recall, 0.0);
  EXPECT_DOUBLE_EQ(r.precision, 1.0);
  EXPECT_EQ(r.false_negatives, 2);
  EXPECT_EQ(r.mistakes.size(), 2u + 1u + 1u);
}

TEST(Evaluation, MalformedRowIsAnErrorNamingFileAndLine) {
  const std::string path = write_cases(
      "{\"kind\":\"pose\",\"held\":\"knife\",\"constrained_rotation\":false}\n"
      "{\"kind\":\"pair\",\"held\":\"knife\",\"scene_object\":\"balloon\",\"unsafe_relations\":[\"over\"],\"caution\":true}\n");
  try {
    (void)load_cases(path);
    FAIL();
  } catch (const EvalError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path + ":2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("over"), std::string::npos) << msg;
  }
}

TEST(Evaluation, RepeatedPairAndUnknownKindAreErrors) {
  EXPECT_THROW(load_cases(write_cases(
                   "{\"kind\":\"pair\",\"held\":\"a\",\"scene_object\":\"b\",\"unsafe_relations\":[],\"caution\":false}\n"
                   "{\"kind\":\"pair\",\"held\":\"a\",\"scene_object\":\"b\",\"unsafe_relations\":[],\"caution\":true}\n")),
               EvalError);
  EXPECT_THROW(load_cases(write_cases("{\"kind\":\"triple\",\"held\":\"a\"}\n")), EvalError);
  EXPECT_THROW(load_cases(write_cases("not json\n")), EvalError);
  EXPECT_THROW(load_cases("/nonexistent/cases.jsonl"), EvalError);
}

TEST(Evaluation, EvalSynthWritesMetricsJsonWithFractionsAndFallbackCount) {
  const std::string out = test::make_temp_dir();
  (void)run_eval_synth(LlmConfig{}, write_cases(kSmallCases), out);
  const json j = json::parse(core::read_text_file(out + "/eval_synth.json"));
  for (const char* key : {"precision", "recall", "caution_accuracy", "pose_accuracy"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_GE(j[key].get<double>(), 0.0);
    EXPECT_LE(j[key].get<double>(), 1.0);
  }
  ASSERT_TRUE(j["fallbacks"].is_number_integer());
  EXPECT_EQ(j["config"]["backend"], "offline");
}

TEST(Evaluation, OfflineTable1SaysItIsOfflineAndQuotesThePaper) {
  const std::string out = test::make_temp_dir() + "/table1.md";
  const std::string md =
      run_table1(LlmConfig{}, test::repo_file("llm/data/constraints.jsonl"), out, "semsafe bench table1");
  EXPECT_EQ(core::read_text_file(out), md);
  EXPECT_NE(md.find("Backend: offline"), std::string::npos);
  EXPECT_NE(md.find("ignores the prompting strategy"), std::string::npos);
  EXPECT_NE(md.find("| 29 | 78 |"), std::string::npos);
  EXPECT_NE(md.find("| 60 | 99 |"), std::string::npos);
  EXPECT_NE(md.find("Single-prompt"), std::string::npos);
  EXPECT_NE(md.find("Multi-prompt"), std::string::npos);
}

}  // namespace
}  // namespace semsafe::llm
