// The case stage of the benchmark: a rendered, mapped scan and a synthesised context stand in for
// the scene description and the labelled dataset, and the episodes run on them.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "bench/runner/case_pipeline.h"
#include "bench/runner/episode.h"
#include "core/io.h"
#include "perception/map_io.h"
#include "robot/backend_config.h"
#include "support/test_data.h"

namespace semsafe::runner {
namespace {

// A small, fast scan: 8 frames of 320x240 with noise.
PipelineSettings small_scan() {
  PipelineSettings p;
  p.envelopes = EnvelopeSource::kPerception;
  p.context = ContextSource::kSynthesised;
  p.frames = 8;
  p.width = 320;
  p.height = 240;
  return p;
}

struct ScannedBooks : ::testing::Test {
  static void SetUpTestSuite() {
    tmp = new test::TempDir;
    scene = new sim::SceneDescription(sim::load_scene("books", 1));
    objects = new std::vector<envelopes::ObjectPoints>(case_objects(*scene, small_scan(), tmp->path(), 0.01, nullptr));
  }
  static void TearDownTestSuite() {
    delete objects;
    delete scene;
    delete tmp;
  }
  static test::TempDir* tmp;
  static sim::SceneDescription* scene;
  static std::vector<envelopes::ObjectPoints>* objects;
};
test::TempDir* ScannedBooks::tmp = nullptr;
sim::SceneDescription* ScannedBooks::scene = nullptr;
std::vector<envelopes::ObjectPoints>* ScannedBooks::objects = nullptr;

TEST_F(ScannedBooks, TheMapFindsEverySceneLabel) {
  std::set<std::string> mapped, truth;
  for (const auto& o : *objects) mapped.insert(o.label);
  for (const auto& l : scene->labels()) truth.insert(l);
  EXPECT_EQ(mapped, truth);
}

TEST_F(ScannedBooks, TheTableIsTheSupportAndNothingElseIs) {
  for (const auto& o : *objects) EXPECT_EQ(o.is_support, o.label == "table") << o.name;
}

TEST_F(ScannedBooks, EveryMappedObjectHasPartsWithEnoughPointsToFit) {
  for (const auto& o : *objects) {
    ASSERT_FALSE(o.parts.empty()) << o.name;
    for (const auto& part : o.parts) EXPECT_GE(part.size(), 4u) << o.name;
  }
}

TEST_F(ScannedBooks, TheScanIsMappedOnceAndNoImagesAreLeft) {
  const std::string map_dir = case_map_dir(tmp->path(), "books", 1, small_scan());
  ASSERT_TRUE(std::filesystem::exists(map_dir + "/map.json"));
  EXPECT_FALSE(std::filesystem::exists(map_dir + ".dataset"));
  const auto before = std::filesystem::last_write_time(map_dir + "/map.json");
  prepare_case_map(*scene, small_scan(), tmp->path());
  EXPECT_EQ(std::filesystem::last_write_time(map_dir + "/map.json"), before);
}

TEST_F(ScannedBooks, ScansWithOtherSettingsGetTheirOwnMapAndContext) {
  PipelineSettings other = small_scan();
  other.frames += 1;
  EXPECT_NE(case_map_dir(tmp->path(), "books", 1, other), case_map_dir(tmp->path(), "books", 1, small_scan()));
  EXPECT_NE(case_context_path(tmp->path(), "books", 1, "knife", other),
            case_context_path(tmp->path(), "books", 1, "knife", small_scan()));
  PipelineSettings other_llm = small_scan();
  other_llm.llm = {{"backend", "offline"}, {"model", "x"}};
  EXPECT_EQ(case_map_dir(tmp->path(), "books", 1, other_llm), case_map_dir(tmp->path(), "books", 1, small_scan()));
  EXPECT_NE(case_context_path(tmp->path(), "books", 1, "knife", other_llm),
            case_context_path(tmp->path(), "books", 1, "knife", small_scan()));
}

TEST_F(ScannedBooks, CaseInputsHoldTheContextAndTheEnvelopesFittedForIt) {
  CaseSource source;
  source.held = "cup of water";
  source.pipeline = small_scan();
  source.cases_dir = tmp->path();
  const auto in = prepare_case_inputs(*scene, source);
  EXPECT_EQ(in.context.held, "cup of water");
  EXPECT_FALSE(in.envelopes.semantic.empty());
  EXPECT_EQ(in.envelopes.environment.size(), objects->size());   // every mapped object, always
  for (const auto& e : in.envelopes.semantic) EXPECT_TRUE(in.context.is_unsafe(e.label, e.relation)) << e.name();
}

TEST_F(ScannedBooks, TheSynthesisedContextNamesTheMapsLabelsAndIsWrittenOnce) {
  const auto c = case_context(*scene, "cup of water", *objects, small_scan(), "", tmp->path(), nullptr);
  EXPECT_EQ(c.held, "cup of water");
  EXPECT_FALSE(c.unsafe_relations.empty());   // water over books is unsafe
  for (const auto& r : c.unsafe_relations)
    EXPECT_TRUE(std::any_of(objects->begin(), objects->end(), [&](const auto& o) { return o.label == r.object; }));
  const std::string path = case_context_path(tmp->path(), "books", 1, "cup of water", small_scan());
  const std::string first = core::read_text_file(path);
  case_context(*scene, "cup of water", *objects, small_scan(), "", tmp->path(), nullptr);
  EXPECT_EQ(core::read_text_file(path), first);
}

TEST_F(ScannedBooks, SemanticFilterOnPerceivedEnvelopesKeepsTheTrueSceneFree) {
  EpisodeConfig c;
  c.scene = "books";
  c.seed = 1;
  c.held = "cup of water";
  c.operator_kind = "adversarial";
  c.steps = 600;
  c.pipeline = small_scan();
  c.cases_dir = tmp->path();
  c.log_steps = false;
  const auto s = run_episode(c, tmp->file("episode"));
  EXPECT_EQ(s.violations.any, 0) << s.json["violations"].dump();
  EXPECT_EQ(s.json["pipeline"]["envelopes"], "perception");
  EXPECT_GT(s.json["num_semantic_envelopes"].get<int>(), 0);
}

TEST_F(ScannedBooks, ASavedMapDrivesTheEnvelopesAsOnARealRecording) {
  PipelineSettings p;
  p.envelopes = EnvelopeSource::kMap;
  p.map_dir = case_map_dir(tmp->path(), "books", 1, small_scan());
  const auto from_map = case_objects(*scene, p, tmp->file("unused"), 0.01, nullptr);
  ASSERT_EQ(from_map.size(), objects->size());
  for (std::size_t i = 0; i < from_map.size(); ++i) EXPECT_EQ(from_map[i].name, (*objects)[i].name);
  EXPECT_FALSE(std::filesystem::exists(tmp->file("unused")));   // nothing rendered
}

TEST(PipelineSettings, RoundTripsThroughJson) {
  const auto p = small_scan();
  const auto back = parse_pipeline_settings(to_json(p), "test");
  EXPECT_EQ(to_json(back), to_json(p));
}

TEST(PipelineSettings, ErrorsNameTheField) {
  auto message = [](const char* text) {
    try {
      parse_pipeline_settings(nlohmann::json::parse(text), "run.json: pipeline");
    } catch (const robot::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"envelopes":"dreams"})").find("run.json: pipeline: envelopes: unknown source 'dreams'"),
            std::string::npos);
  EXPECT_NE(message(R"({"envelopes":"map"})").find("needs 'map_dir'"), std::string::npos);
  EXPECT_NE(message(R"({"fitter":"magic"})").find("fitter"), std::string::npos);
  EXPECT_NE(message(R"({"frames":1})").find("frames"), std::string::npos);
  EXPECT_NE(message(R"({"colour":1})").find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(message(R"({"llm":{"api_key":"x"}})").find("llm"), std::string::npos);
}

TEST(CaseObjects, AMissingMapIsAnErrorNamingTheFolder) {
  const test::TempDir tmp;
  PipelineSettings p;
  p.envelopes = EnvelopeSource::kMap;
  p.map_dir = tmp.file("no_such_map");
  try {
    case_objects(sim::load_scene("books", 1), p, tmp.path(), 0.01, nullptr);
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_map"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semsafe::runner
