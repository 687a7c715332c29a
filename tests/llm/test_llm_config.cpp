// Configuration: defaults, sections, overrides, and the refusal of anything that looks like a key.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "llm/synth/llm_config.h"

namespace semsafe::llm {
namespace {

using nlohmann::json;

TEST(LlmConfig, DefaultsAreOfflineMultiPromptWithFiveVotes) {
  const LlmConfig c = llm_config_from_json(json::object(), "t");
  EXPECT_EQ(c.backend, BackendKind::kOffline);
  EXPECT_EQ(c.voting.strategy, Strategy::kMulti);
  EXPECT_EQ(c.voting.votes, 5);
  EXPECT_GT(c.voting.sampling.temperature, 0.0);
  EXPECT_EQ(c.openai.api_key_env, "OPENAI_API_KEY");
  EXPECT_EQ(c.cache.mode, CacheMode::kOff);
}

TEST(LlmConfig, ReadsOpenAiAndCacheSections) {
  const LlmConfig c = llm_config_from_json(json::parse(R"({
      "backend": "openai", "strategy": "single", "votes": 3, "temperature": 0.5,
      "openai": {"base_url": "http://127.0.0.1:9/v1", "model": "m", "api_key_env": "MY_KEY", "concurrency": 4},
      "cache": {"mode": "replay", "dir": "/tmp/c"}})"),
                                           "t");
  EXPECT_EQ(c.backend, BackendKind::kOpenAi);
  EXPECT_EQ(c.voting.strategy, Strategy::kSingle);
  EXPECT_EQ(c.voting.votes, 3);
  EXPECT_EQ(c.openai.model, "m");
  EXPECT_EQ(c.openai.api_key_env, "MY_KEY");
  EXPECT_EQ(c.openai.concurrency, 4);
  EXPECT_EQ(c.cache.mode, CacheMode::kReplay);
  EXPECT_EQ(c.cache.dir, "/tmp/c");
}

TEST(LlmConfig, TokenBudgetIsAutomaticUnlessSetAndBoundedByItsLimit) {
  const LlmConfig d = llm_config_from_json(json::object(), "t");
  EXPECT_EQ(d.voting.sampling.max_tokens, 0);   // from the expected answer size
  EXPECT_EQ(to_json(d)["max_tokens"], "auto");
  EXPECT_EQ(d.voting.max_tokens_limit, 8192);
  const LlmConfig c = llm_config_from_json(
      json::parse(R"({"max_tokens": 300, "max_tokens_limit": 1200, "openai": {"jitter_seed": 9}})"), "t");
  EXPECT_EQ(c.voting.sampling.max_tokens, 300);
  EXPECT_EQ(c.voting.max_tokens_limit, 1200);
  EXPECT_EQ(c.openai.jitter_seed, 9u);
  EXPECT_EQ(llm_config_from_json(json::parse(R"({"max_tokens": "auto"})"), "t").voting.sampling.max_tokens, 0);
  for (const char* doc : {R"({"max_tokens": 8})", R"({"max_tokens": 500, "max_tokens_limit": 400})",
                          R"({"max_tokens_limit": 8})"}) {
    try {
      (void)llm_config_from_json(json::parse(doc), "cfg.json");
      ADD_FAILURE() << doc;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("cfg.json: max_tokens"), std::string::npos) << e.what();
    }
  }
}

TEST(LlmConfig, RefusesAnApiKeyInTheFile) {
  for (const char* doc : {R"({"api_key": "sk-x"})", R"({"openai": {"api_key": "sk-x"}})"}) {
    try {
      (void)llm_config_from_json(json::parse(doc), "cfg.json");
      FAIL() << doc;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("environment variable"), std::string::npos);
      EXPECT_EQ(std::string(e.what()).find("sk-x"), std::string::npos) << "the message must not echo the key";
    }
  }
}

TEST(LlmConfig, UnknownKeysAndBadValuesAreErrorsNamingThem) {
  auto message = [](const char* doc) {
    try {
      (void)llm_config_from_json(json::parse(doc), "cfg.json");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(R"({"vote": 5})").find("'vote'"), std::string::npos);
  EXPECT_NE(message(R"({"votes": 0})").find("votes"), std::string::npos);
  EXPECT_NE(message(R"({"backend": "gpt"})").find("backend"), std::string::npos);
  EXPECT_NE(message(R"({"openai": {"concurrency": 0}})").find("concurrency"), std::string::npos);
  EXPECT_NE(message(R"({"openai": {"base_url": "ftp://x"}})").find("base_url"), std::string::npos);
  EXPECT_NE(message(R"({"cache": {"mode": "sometimes"}})").find("cache.mode"), std::string::npos);
  EXPECT_NE(message(R"({"temperature": "hot"})").find("temperature"), std::string::npos);
}

TEST(LlmConfig, CommandLineOverridesWin) {
  LlmOverrides o;
  o.backend = "openai";
  o.strategy = "single";
  o.votes = 7;
  o.cache_mode = "record";
  o.cache_dir = "/tmp/x";
  const LlmConfig c = apply(LlmConfig{}, o);
  EXPECT_EQ(c.backend, BackendKind::kOpenAi);
  EXPECT_EQ(c.voting.strategy, Strategy::kSingle);
  EXPECT_EQ(c.voting.votes, 7);
  EXPECT_EQ(c.cache.mode, CacheMode::kRecord);
  LlmOverrides bad;
  bad.votes = -1;
  EXPECT_THROW(apply(LlmConfig{}, bad), ConfigError);
}

TEST(LlmConfig, ResultJsonNamesTheKeyVariableButHoldsNoKey) {
  LlmConfig c;
  c.openai.api_key_env = "SOME_VAR";
  const json j = to_json(c);
  EXPECT_EQ(j["openai"]["api_key_env"], "SOME_VAR");
  EXPECT_FALSE(j["openai"].contains("api_key"));
}

}  // namespace
}  // namespace semsafe::llm
