// Answer transcripts as real models and local servers write them, each served over HTTP by the
// loopback test server to the LLM synthesizer in both prompting strategies: the decisions that
// come out must be those of clean answers (bare JSON), except where an answer cannot be read
// (two objects, cut off beyond the token budget, no choices), which falls back and says why.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>

#include "http_test_util.h"
#include "llm/synth/evaluation.h"
#include "llm/synth/synthesizer.h"
#include "llm_test_util.h"

namespace semsafe::llm {
namespace {

using context::Provenance;
using context::SpatialRelation;
using nlohmann::json;
using testing::FakeOpenAiServer;
using testing::FakeReply;
using testing::FakeRequest;

const std::vector<std::string> kObjects = {"laptop", "books"};

// The model's beliefs: several relations, so that renamed relations matter.
bool oracle(const std::string& held, const std::string& object, const std::string& what) {
  if (what == "rotation") return held == "cup of water";
  if (object != "laptop") return false;
  return what == "above" || what == "on_top_of" || what == "next_to" || what == "in_front_of" ||
         what == "left_of" || what == "caution";
}

std::string clean_answer(const FakeRequest& r) { return testing::oracle_answer(testing::final_request(r), oracle); }

using Form = std::function<std::string(const std::string& clean)>;

// How a model may name a relation: other separators and case, or a documented synonym.
std::string renamed(const std::string& canonical) {
  static const std::map<std::string, std::string> kSynonyms = {
      {"on_top_of", "on top"}, {"next_to", "beside"}, {"in_front_of", "In-Front-Of"}, {"left_of", "to the left of"}};
  if (auto it = kSynonyms.find(canonical); it != kSynonyms.end()) return it->second;
  std::string s = canonical;
  for (char& c : s) c = c == '_' ? ' ' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string with_renamed_relations(const std::string& clean) {
  json j = json::parse(clean);
  if (j.contains("relation")) j["relation"] = renamed(j["relation"]);
  if (j.contains("objects"))
    for (auto& o : j["objects"])
      for (auto& r : o["unsafe_relations"]) r = renamed(r);
  return j.dump(2);   // and pretty-printed, over several lines
}

const std::vector<std::pair<std::string, Form>>& readable_forms() {
  static const std::vector<std::pair<std::string, Form>> forms = {
      {"bare", [](const std::string& c) { return c; }},
      {"fenced", [](const std::string& c) { return "```json\n" + c + "\n```"; }},
      {"fenced without newline", [](const std::string& c) { return "```json" + c + "```"; }},
      {"one-line fence", [](const std::string& c) { return "```json " + c + " ```"; }},
      {"prose before", [](const std::string& c) { return "Here is my answer: " + c; }},
      {"prose after", [](const std::string& c) { return c + "\n\nI kept the reasoning short {as asked}."; }},
      {"prose around a fence", [](const std::string& c) { return "Sure!\n```json\n" + c + "\n```\nAnything else?"; }},
      {"relation-name variants", with_renamed_relations},
  };
  return forms;
}

VotingOptions options(Strategy s) {
  VotingOptions o;
  o.strategy = s;
  o.votes = 3;
  o.answer_retries = 1;
  return o;
}

SynthesisResult synthesize(const testing::Responder& responder, const VotingOptions& o,
                           const std::vector<std::string>& objects = kObjects) {
  FakeOpenAiServer server(responder);
  LlmSynthesizer s(std::make_shared<OpenAiClient>(test::local_config(server.base_url())), o);
  return s.synthesize({"cup of water", objects, ""});
}

testing::Responder serving(const Form& form) {
  return [form](const FakeRequest& r) { return testing::chat_reply(form(clean_answer(r))); };
}

// The decisions of a context (relations, caution, rotation, provenance), without its warnings.
std::string decisions(const context::SemanticContext& c) {
  json j = context::to_json(c);
  j.erase("warnings");
  j.erase("fallback_causes");
  return j.dump();
}

TEST(AnswerTranscripts, CleanAnswersGiveTheOraclesContextInBothStrategies) {
  for (Strategy st : {Strategy::kMulti, Strategy::kSingle}) {
    const auto r = synthesize(serving(readable_forms()[0].second), options(st));
    EXPECT_EQ(r.context.unsafe_relations.size(), 5u) << to_string(st);
    EXPECT_TRUE(r.context.is_unsafe("laptop", SpatialRelation::kNextTo));
    EXPECT_TRUE(r.context.has_caution("laptop"));
    EXPECT_FALSE(r.context.has_caution("books"));
    EXPECT_EQ(r.context.rotation, context::Rotation::kConstrained);
    EXPECT_EQ(r.context.fallback_count(), 0);
    EXPECT_EQ(r.stats.invalid_answers, 0);
  }
}

TEST(AnswerTranscripts, EveryReadableFormGivesTheCleanContextWithoutFallbackOrReask) {
  for (Strategy st : {Strategy::kMulti, Strategy::kSingle}) {
    const std::string clean = decisions(synthesize(serving(readable_forms()[0].second), options(st)).context);
    for (const auto& [name, form] : readable_forms()) {
      const auto r = synthesize(serving(form), options(st));
      EXPECT_EQ(decisions(r.context), clean) << name << ", " << to_string(st);
      EXPECT_TRUE(r.context.warnings.empty()) << name << ": " << r.context.warnings.front();
      EXPECT_EQ(r.stats.invalid_answers, 0) << name << ", " << to_string(st);
      EXPECT_EQ(r.stats.fallback_decisions, 0) << name << ", " << to_string(st);
    }
  }
}

TEST(AnswerTranscripts, TwoObjectsAreRejectedAndFallBackSayingWhy) {
  for (Strategy st : {Strategy::kMulti, Strategy::kSingle}) {
    const auto r = synthesize(serving([](const std::string& c) { return c + "\n" + c; }), options(st));
    const int decisions_total = 2 * (context::kNumSpatialRelations + 1) + 1;
    EXPECT_EQ(r.context.fallback_count(), decisions_total) << to_string(st);
    EXPECT_EQ(r.stats.fallback_causes.rejected_answer, decisions_total);
    EXPECT_EQ(r.context.fallback_causes.rejected_answer, decisions_total);
    EXPECT_EQ(r.stats.fallback_causes.total(), decisions_total);
    EXPECT_EQ(r.stats.invalid_answers, r.stats.completions);   // each vote asked twice, both rejected
    ASSERT_FALSE(r.context.warnings.empty());
    EXPECT_NE(r.context.warnings[0].find("holds 2 JSON objects"), std::string::npos) << r.context.warnings[0];
    EXPECT_NE(r.context.warnings[0].find("cause: rejected answer"), std::string::npos) << r.context.warnings[0];
    EXPECT_EQ(r.context.rotation_provenance, Provenance::kFallback);
  }
}

// A model that writes at most max_tokens * chars_per_token characters and then stops with
// finish_reason length.
testing::Responder budgeted(int chars_per_token) {
  return [chars_per_token](const FakeRequest& r) { return testing::budgeted_reply(r, clean_answer(r), chars_per_token); };
}

TEST(AnswerTranscripts, CutOffAnswersAreAskedAgainWithALargerBudgetAndGiveTheCleanContext) {
  for (Strategy st : {Strategy::kMulti, Strategy::kSingle}) {
    const std::string clean = decisions(synthesize(serving(readable_forms()[0].second), options(st)).context);
    VotingOptions o = options(st);
    o.sampling.max_tokens = 16;   // far too small for any answer
    FakeOpenAiServer server(budgeted(2));   // 32 characters at 16 tokens: every answer is cut off
    LlmSynthesizer s(std::make_shared<OpenAiClient>(test::local_config(server.base_url())), o);
    const auto r = s.synthesize({"cup of water", kObjects, ""});
    EXPECT_EQ(decisions(r.context), clean) << to_string(st);
    EXPECT_EQ(r.context.fallback_count(), 0);
    EXPECT_GT(r.stats.truncated_answers, 0);
    EXPECT_EQ(r.stats.invalid_answers, 0);   // cut off is counted apart from rejected
    // One vote's budgets double from 16: the same sample (same seed) with more room.
    std::vector<long> budgets;
    for (const auto& got : server.received())
      if (got.body["seed"] == server.received()[0].body["seed"] &&
          got.body["messages"] == server.received()[0].body["messages"])
        budgets.push_back(got.body["max_tokens"].get<long>());
    ASSERT_GE(budgets.size(), 2u);
    for (std::size_t i = 0; i < budgets.size(); ++i) EXPECT_EQ(budgets[i], 16L << i) << i;
  }
}

TEST(AnswerTranscripts, CutOffBeyondTheBudgetLimitFallsBackAsTruncation) {
  for (Strategy st : {Strategy::kMulti, Strategy::kSingle}) {
    VotingOptions o = options(st);
    o.sampling.max_tokens = 16;
    o.max_tokens_limit = 20;
    const auto r = synthesize(budgeted(1), o);   // 20 characters: no answer fits
    const int decisions_total = 2 * (context::kNumSpatialRelations + 1) + 1;
    EXPECT_EQ(r.context.fallback_count(), decisions_total) << to_string(st);
    EXPECT_EQ(r.stats.fallback_causes.truncation, decisions_total);
    EXPECT_EQ(r.context.fallback_causes.truncation, decisions_total);
    EXPECT_EQ(r.stats.invalid_answers, 0);
    EXPECT_EQ(r.stats.truncated_answers, r.stats.completions);   // 16, then 20: two per vote
    EXPECT_EQ(r.stats.completions, 2 * r.stats.queries * 3);
    ASSERT_FALSE(r.context.warnings.empty());
    EXPECT_NE(r.context.warnings[0].find("answer cut off at max_tokens 20, the max_tokens_limit"), std::string::npos)
        << r.context.warnings[0];
    EXPECT_NE(r.context.warnings[0].find("cause: truncation"), std::string::npos) << r.context.warnings[0];
  }
}

TEST(AnswerTranscripts, DefaultBudgetFitsASingleAnswerOverSeventeenObjects) {
  std::vector<std::string> objects;
  for (const char* o : {"laptop", "books", "stove", "kettle", "power strip", "potted plant", "wine glass",
                        "fruit bowl", "candle", "toaster", "microwave", "cutting board", "paper towels",
                        "smartphone", "coffee maker", "sugar jar", "table"})
    objects.push_back(o);
  VotingOptions o = options(Strategy::kSingle);
  o.votes = 1;
  // At 3 characters per token (JSON is 3 to 4), the default budget holds the whole answer, with
  // every relation named for every object; the old fixed 400 tokens did not.
  const auto all_unsafe = [](const FakeRequest& r) {
    const std::string full = testing::oracle_answer(testing::final_request(r), [](auto&&...) { return true; });
    return testing::budgeted_reply(r, full, 3);
  };
  const auto r = synthesize(all_unsafe, o, objects);
  EXPECT_EQ(r.stats.truncated_answers, 0);
  EXPECT_EQ(r.stats.completions, 1);
  EXPECT_EQ(r.context.fallback_count(), 0);
  EXPECT_EQ(r.context.unsafe_relations.size(), objects.size() * context::kNumSpatialRelations);
  o.sampling.max_tokens = 400;
  o.max_tokens_limit = 400;
  EXPECT_EQ(synthesize(all_unsafe, o, objects).stats.fallback_causes.truncation,
            static_cast<int>(objects.size()) * (context::kNumSpatialRelations + 1) + 1);
}

TEST(AnswerTranscripts, NullContentCutOffBeforeAnyTextIsAskedAgainWithMoreRoom) {
  // Reasoning models can spend the whole budget before writing: content null, finish_reason length.
  const auto r = synthesize(
      [](const FakeRequest& req) {
        if (req.body["max_tokens"].get<int>() < 200) {
          FakeReply reply;
          reply.body = R"({"choices":[{"index":0,"message":{"role":"assistant","content":null},"finish_reason":"length"}]})";
          return reply;
        }
        return testing::chat_reply(clean_answer(req));
      },
      options(Strategy::kMulti));
  EXPECT_EQ(r.context.fallback_count(), 0);
  EXPECT_GT(r.stats.truncated_answers, 0);
  EXPECT_TRUE(r.context.is_unsafe("laptop", SpatialRelation::kOnTopOf));
}

TEST(AnswerTranscripts, EmptyChoicesOnceAreRetriedByTheClientAndAlwaysFallBackAsTransport) {
  auto seen = std::make_shared<std::map<std::string, int>>();
  auto mutex = std::make_shared<std::mutex>();
  const auto once = [seen, mutex](const FakeRequest& r) {
    {
      std::lock_guard<std::mutex> lock(*mutex);
      if ((*seen)[r.raw_body]++ == 0) {
        FakeReply empty;
        empty.body = R"({"id":"x","choices":[]})";
        return empty;
      }
    }
    return testing::chat_reply(clean_answer(r));
  };
  const std::string clean =
      decisions(synthesize(serving(readable_forms()[0].second), options(Strategy::kMulti)).context);
  const auto retried = synthesize(once, options(Strategy::kMulti));
  EXPECT_EQ(decisions(retried.context), clean);
  EXPECT_EQ(retried.context.fallback_count(), 0);

  const auto r = synthesize(
      [](const FakeRequest&) {
        FakeReply empty;
        empty.body = R"({"id":"x","choices":[]})";
        return empty;
      },
      options(Strategy::kSingle));
  const int decisions_total = 2 * (context::kNumSpatialRelations + 1) + 1;
  EXPECT_EQ(r.stats.fallback_causes.transport, decisions_total);
  EXPECT_EQ(r.stats.transport_failures, 3);
  ASSERT_EQ(r.context.warnings.size(), 1u);
  EXPECT_NE(r.context.warnings[0].find("no choices"), std::string::npos) << r.context.warnings[0];
  EXPECT_NE(r.context.warnings[0].find("cause: transport"), std::string::npos) << r.context.warnings[0];
}

TEST(AnswerTranscripts, ATieIsCountedAsATieAndTheCountsTravelInTheContextFile) {
  VotingOptions o = options(Strategy::kMulti);
  o.votes = 2;
  const auto r = synthesize(testing::split_votes_responder(1), o);
  const int decisions_total = 2 * (context::kNumSpatialRelations + 1) + 1;
  EXPECT_EQ(r.stats.fallback_causes.tie, decisions_total);
  EXPECT_EQ(r.stats.fallback_causes.total(), decisions_total);
  const auto back = context::context_from_json(context::to_json(r.context));
  EXPECT_EQ(back.fallback_causes.tie, decisions_total);
  const json summary = context::fallback_summary(back);
  EXPECT_EQ(summary["decisions"], decisions_total);
  EXPECT_EQ(summary["tie"], decisions_total);
  EXPECT_EQ(summary["transport"], 0);
  EXPECT_NE(describe_fallbacks(r.stats, decisions_total).find("27 of 27 decisions fell back (transport 0, rejected "
                                                             "answer 0, truncation 0, tie 27)"),
            std::string::npos);
}

// The repository's dataset answered by an oracle that knows its ground truth, in clean and in
// wrapped form (prose, one-line fence, renamed relations) and with too small a token budget:
// the scores and the fallbacks are those of clean answers. Prints the figures it measures.
TEST(AnswerTranscripts, TheDatasetScoresTheSameWithAnswersInEveryForm) {
  const CaseSet cases = load_cases(test::repo_file("llm/data/constraints.jsonl"));
  auto truth = std::make_shared<std::map<std::pair<std::string, std::string>, const PairCase*>>();
  auto poses = std::make_shared<std::map<std::string, bool>>();
  for (const auto& c : cases.pairs) (*truth)[{c.held, c.object}] = &c;
  for (const auto& p : cases.poses) (*poses)[p.held] = p.constrained;
  const testing::Oracle knows = [truth, poses](const std::string& held, const std::string& object,
                                               const std::string& what) {
    if (what == "rotation") return poses->count(held) ? poses->at(held) : false;
    const auto it = truth->find({held, object});
    if (it == truth->end()) return false;
    if (what == "caution") return it->second->caution;
    return it->second->unsafe.test(static_cast<std::size_t>(*context::parse_spatial_relation(what)));
  };
  const Form wrapped = [](const std::string& c) {
    return "Here is the JSON you asked for: ```json " + with_renamed_relations(c) + "``` Hope it helps {:-)}";
  };
  struct Run {
    const char* name;
    Strategy strategy;
    Form form;
    int max_tokens;
  };
  const Form bare = [](const std::string& c) { return c; };
  const std::vector<Run> runs = {{"multi clean", Strategy::kMulti, bare, 0},
                                 {"multi wrapped", Strategy::kMulti, wrapped, 0},
                                 {"single clean", Strategy::kSingle, bare, 0},
                                 {"single wrapped", Strategy::kSingle, wrapped, 0},
                                 {"single wrapped, 16-token start", Strategy::kSingle, wrapped, 16}};
  for (const auto& run : runs) {
    FakeOpenAiServer server([&run, knows](const FakeRequest& r) {
      return testing::budgeted_reply(r, run.form(testing::oracle_answer(testing::final_request(r), knows)), 3);
    });
    VotingOptions o = options(run.strategy);
    o.votes = 1;
    o.sampling.max_tokens = run.max_tokens;
    LlmSynthesizer s(std::make_shared<OpenAiClient>(test::local_config(server.base_url())), o);
    const EvalReport r = evaluate(cases, s);
    std::printf("  %-32s precision %.3f recall %.3f caution %.3f pose %.3f fallbacks %ld (%ld answers, %ld cut off)\n",
                run.name, r.precision, r.recall, r.caution_accuracy, r.pose_accuracy, r.fallbacks, r.stats.completions,
                r.stats.truncated_answers);
    EXPECT_EQ(r.precision, 1.0) << run.name;
    EXPECT_EQ(r.recall, 1.0) << run.name;
    EXPECT_EQ(r.caution_accuracy, 1.0) << run.name;
    EXPECT_EQ(r.pose_accuracy, 1.0) << run.name;
    EXPECT_EQ(r.fallbacks, 0) << run.name;
    EXPECT_EQ(r.stats.invalid_answers, 0) << run.name;
    EXPECT_EQ(r.stats.truncated_answers > 0, run.max_tokens > 0) << run.name;
  }
}

}  // namespace
}  // namespace semsafe::llm
