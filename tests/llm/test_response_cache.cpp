// The response cache: content-addressed keys, record then replay with the server stopped, replay
// misses as errors, stored failures, and no API key in any file or log.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "http_test_util.h"
#include "llm/synth/evaluation.h"
#include "llm/synth/llm_config.h"
#include "llm/synth/response_cache.h"
#include "llm_test_util.h"

namespace semsafe::llm {
namespace {

using nlohmann::json;
using testing::FakeOpenAiServer;
using testing::FakeReply;
using testing::FakeRequest;

bool water_oracle(const std::string& held, const std::string& object, const std::string& what) {
  if (what == "rotation") return held == "cup of water";
  return held == "cup of water" && object == "laptop" && (what == "above" || what == "caution");
}

LlmConfig openai_config(const std::string& url, CacheMode mode, const std::string& dir) {
  LlmConfig c;
  c.backend = BackendKind::kOpenAi;
  c.openai = test::local_config(url);
  c.voting.votes = 2;
  c.cache.mode = mode;
  c.cache.dir = dir;
  return c;
}

const SynthesisRequest kRequest{"cup of water", {"laptop", "table"}, ""};

TEST(ResponseCache, KeyDependsOnModelPromptAndSamplingButNotOnTheTag) {
  CompletionRequest r;
  r.messages = {{"user", "q"}};
  const std::string base = cache_key("m", r);
  EXPECT_EQ(base.size(), 64u);
  CompletionRequest tagged = r;
  tagged.tag = "another name";
  EXPECT_EQ(cache_key("m", tagged), base);
  EXPECT_NE(cache_key("other model", r), base);
  CompletionRequest changed = r;
  changed.messages[0].content = "q?";
  EXPECT_NE(cache_key("m", changed), base);
  changed = r;
  changed.seed = 1;
  EXPECT_NE(cache_key("m", changed), base);
  changed = r;
  changed.sampling.temperature = 0.2;
  EXPECT_NE(cache_key("m", changed), base);
  changed = r;
  changed.sampling.json_mode = false;
  EXPECT_NE(cache_key("m", changed), base);
}

TEST(ResponseCache, RecordedRunReplaysIdenticallyWithTheServerStopped) {
  const std::string dir = test::make_temp_dir();
  std::string recorded;
  int asked = 0;
  {
    FakeOpenAiServer server(testing::oracle_responder(water_oracle));
    recorded = synth_context_json(openai_config(server.base_url(), CacheMode::kRecord, dir), kRequest);
    asked = server.request_count();
    // A second recording run is served from the cache.
    EXPECT_EQ(synth_context_json(openai_config(server.base_url(), CacheMode::kRecord, dir), kRequest), recorded);
    EXPECT_EQ(server.request_count(), asked);
  }
  EXPECT_EQ(asked, (2 * 13 + 1) * 2);
  EXPECT_EQ(test::count_files(dir), asked);
  const std::string replayed =
      synth_context_json(openai_config(test::port_url(testing::closed_port()), CacheMode::kReplay, dir), kRequest);
  EXPECT_EQ(replayed, recorded);
  EXPECT_NE(replayed.find("\"above\""), std::string::npos);
}

TEST(ResponseCache, ReplayKeepsTheFinishReasonOfACutOffAnswer) {
  const std::string dir = test::make_temp_dir();
  CompletionRequest r;
  r.messages = {{"user", "q"}};
  {
    FakeOpenAiServer server([](const FakeRequest&) { return testing::chat_reply("{\"a\":", "length"); });
    CachingChatClient record(std::make_unique<OpenAiClient>(test::local_config(server.base_url())), "fake-model",
                             {CacheMode::kRecord, dir});
    ASSERT_TRUE(record.complete({r})[0].truncated());
  }
  CachingChatClient replay(nullptr, "fake-model", {CacheMode::kReplay, dir});
  const auto got = replay.complete({r});
  EXPECT_TRUE(got[0].from_cache);
  EXPECT_TRUE(got[0].truncated());
  EXPECT_EQ(got[0].content, "{\"a\":");
}

TEST(ResponseCache, ReplayMissIsAnErrorNamingTheQueryAndMakesNoRequest) {
  FakeOpenAiServer server(testing::oracle_responder(water_oracle));
  const std::string dir = test::make_temp_dir();
  try {
    (void)synth_context_json(openai_config(server.base_url(), CacheMode::kReplay, dir), kRequest);
    FAIL() << "expected CacheMissError";
  } catch (const CacheMissError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("pair(held=\"cup of water\""), std::string::npos) << msg;
    EXPECT_NE(msg.find(dir), std::string::npos) << msg;
  }
  EXPECT_EQ(server.request_count(), 0);
}

TEST(ResponseCache, ReplayReproducesRecordedFailuresAndRecordAsksAgainForThem) {
  const std::string dir = test::make_temp_dir();
  FakeReply down;
  down.status = 500;
  FakeOpenAiServer server([down](const FakeRequest&) { return down; });
  const SynthesisRequest pose_only{"cup of water", {}, ""};
  (void)synth_context_json(openai_config(server.base_url(), CacheMode::kRecord, dir), pose_only);
  const std::string failed =
      synth_context_json(openai_config(test::port_url(testing::closed_port()), CacheMode::kReplay, dir), pose_only);
  EXPECT_NE(failed.find("\"fallback\""), std::string::npos) << failed;

  server.set_responder(testing::oracle_responder(water_oracle));
  const int before = server.request_count();
  const std::string healed = synth_context_json(openai_config(server.base_url(), CacheMode::kRecord, dir), pose_only);
  EXPECT_EQ(server.request_count(), before + 2);
  EXPECT_EQ(healed.find("\"fallback\""), std::string::npos) << healed;
  EXPECT_EQ(synth_context_json(openai_config(test::port_url(testing::closed_port()), CacheMode::kReplay, dir), pose_only),
            healed);
}

TEST(ResponseCache, ApiKeyIsAbsentFromCacheFilesResultFilesAndLogs) {
  test::ScopedEnv env("SEMSAFE_TEST_LLM_KEY", test::kFakeApiKey);
  FakeOpenAiServer server(testing::oracle_responder(water_oracle));
  const std::string cache_dir = test::make_temp_dir();
  const std::string out_dir = test::make_temp_dir();
  core::write_file_atomic(out_dir + "/cases.jsonl",
                          "{\"kind\":\"pair\",\"held\":\"cup of water\",\"scene_object\":\"laptop\","
                          "\"unsafe_relations\":[\"above\"],\"caution\":true}\n"
                          "{\"kind\":\"pose\",\"held\":\"cup of water\",\"constrained_rotation\":true}\n");
  LlmConfig c = openai_config(server.base_url(), CacheMode::kRecord, cache_dir);
  c.openai.api_key_env = "SEMSAFE_TEST_LLM_KEY";
  test::LogCapture logs;
  const EvalReport r = run_eval_synth(c, out_dir + "/cases.jsonl", out_dir);
  EXPECT_DOUBLE_EQ(r.precision, 1.0);
  EXPECT_DOUBLE_EQ(r.recall, 1.0);
  ASSERT_GT(server.request_count(), 0);
  for (const auto& got : server.received()) EXPECT_EQ(got.authorization, "Bearer " + test::kFakeApiKey);

  const std::string cache_files = test::read_tree(cache_dir);
  const std::string result_files = test::read_tree(out_dir);
  ASSERT_NE(cache_files.find("\"content\""), std::string::npos);
  ASSERT_NE(result_files.find("\"precision\""), std::string::npos);
  EXPECT_EQ(cache_files.find(test::kFakeApiKey), std::string::npos);
  EXPECT_EQ(result_files.find(test::kFakeApiKey), std::string::npos);
  EXPECT_EQ(logs.text().find(test::kFakeApiKey), std::string::npos);
  EXPECT_EQ(cache_files.find("Bearer"), std::string::npos);
}

TEST(ResponseCache, CorruptEntryIsAnErrorNamingTheFile) {
  const std::string dir = test::make_temp_dir();
  CompletionRequest r;
  r.messages = {{"user", "q"}};
  r.tag = "q";
  CachingChatClient cache(nullptr, "m", {CacheMode::kReplay, dir});
  const std::string path = cache.entry_path(cache_key("m", r));
  core::write_file_atomic(path, "{ not json");
  try {
    (void)cache.complete({r});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(ResponseCache, OnlyReplayModeWorksWithoutAModelClient) {
  EXPECT_THROW(CachingChatClient(nullptr, "m", {CacheMode::kRecord, "/tmp/x"}), ConfigError);
  EXPECT_NO_THROW(CachingChatClient(nullptr, "m", {CacheMode::kReplay, "/tmp/x"}));
}

}  // namespace
}  // namespace semsafe::llm
