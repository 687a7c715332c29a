#include "llm/synth/llm_config.h"

#include <nlohmann/json.hpp>
#include <set>

#include "core/io.h"

namespace semsafe::llm {
namespace {

using nlohmann::json;

void reject_unknown_keys(const json& j, const std::set<std::string>& allowed, const std::string& where) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key().find("api_key") != std::string::npos && it.key() != "api_key_env")
      throw ConfigError(where + ": '" + it.key() + "' is not accepted: the API key is read only from the "
                        "environment variable named by openai.api_key_env");
    if (!allowed.count(it.key())) throw ConfigError(where + ": unknown key '" + it.key() + "'");
  }
}

template <typename T>
void read(const json& j, const char* key, T& out, const std::string& where) {
  if (!j.contains(key)) return;
  try {
    out = j.at(key).get<T>();
  } catch (const json::exception&) {
    throw ConfigError(where + ": '" + key + "' has the wrong type");
  }
}

std::unique_ptr<OfflineSynthesizer> make_offline(const LlmConfig& c) {
  if (c.knowledge_base.empty()) return std::make_unique<OfflineSynthesizer>();
  return std::make_unique<OfflineSynthesizer>(
      std::make_shared<const KnowledgeBase>(KnowledgeBase::load(c.knowledge_base)));
}

}  // namespace

std::string to_string(BackendKind b) { return b == BackendKind::kOpenAi ? "openai" : "offline"; }

BackendKind parse_backend(const std::string& s) {
  if (s == "offline") return BackendKind::kOffline;
  if (s == "openai") return BackendKind::kOpenAi;
  throw ConfigError("backend must be offline or openai (got '" + s + "')");
}

LlmConfig llm_config_from_json(const json& j, const std::string& where) {
  if (!j.is_object()) throw ConfigError(where + ": expected a JSON object");
  reject_unknown_keys(j, {"backend", "strategy", "votes", "answer_retries", "temperature", "top_p", "max_tokens",
                          "max_tokens_limit", "json_mode", "seed", "knowledge_base", "openai", "cache"},
                      where);
  LlmConfig c;
  try {
    if (j.contains("backend")) c.backend = parse_backend(j.at("backend").get<std::string>());
    if (j.contains("strategy")) c.voting.strategy = parse_strategy(j.at("strategy").get<std::string>());
  } catch (const json::exception&) {
    throw ConfigError(where + ": 'backend' and 'strategy' must be strings");
  } catch (const ConfigError& e) {
    throw ConfigError(where + ": " + e.what());
  }
  read(j, "votes", c.voting.votes, where);
  read(j, "answer_retries", c.voting.answer_retries, where);
  read(j, "temperature", c.voting.sampling.temperature, where);
  read(j, "top_p", c.voting.sampling.top_p, where);
  if (j.contains("max_tokens") && j["max_tokens"] == "auto")
    c.voting.sampling.max_tokens = 0;
  else
    read(j, "max_tokens", c.voting.sampling.max_tokens, where);
  read(j, "max_tokens_limit", c.voting.max_tokens_limit, where);
  read(j, "json_mode", c.voting.sampling.json_mode, where);
  read(j, "seed", c.voting.seed, where);
  read(j, "knowledge_base", c.knowledge_base, where);
  if (j.contains("openai")) {
    const json& o = j["openai"];
    const std::string w = where + ": openai";
    if (!o.is_object()) throw ConfigError(w + ": expected an object");
    reject_unknown_keys(o, {"base_url", "model", "api_key_env", "connect_timeout_ms", "request_timeout_ms",
                            "max_retries", "backoff_initial_ms", "backoff_max_ms", "retry_after_max_ms",
                            "jitter_seed", "concurrency", "send_seed"},
                        w);
    read(o, "base_url", c.openai.base_url, w);
    read(o, "model", c.openai.model, w);
    read(o, "api_key_env", c.openai.api_key_env, w);
    read(o, "connect_timeout_ms", c.openai.connect_timeout_ms, w);
    read(o, "request_timeout_ms", c.openai.request_timeout_ms, w);
    read(o, "max_retries", c.openai.max_retries, w);
    read(o, "backoff_initial_ms", c.openai.backoff_initial_ms, w);
    read(o, "backoff_max_ms", c.openai.backoff_max_ms, w);
    read(o, "retry_after_max_ms", c.openai.retry_after_max_ms, w);
    read(o, "jitter_seed", c.openai.jitter_seed, w);
    read(o, "concurrency", c.openai.concurrency, w);
    read(o, "send_seed", c.openai.send_seed, w);
  }
  if (j.contains("cache")) {
    const json& o = j["cache"];
    const std::string w = where + ": cache";
    if (!o.is_object()) throw ConfigError(w + ": expected an object");
    reject_unknown_keys(o, {"mode", "dir"}, w);
    std::string mode = to_string(c.cache.mode);
    read(o, "mode", mode, w);
    try {
      c.cache.mode = parse_cache_mode(mode);
    } catch (const ConfigError& e) {
      throw ConfigError(where + ": " + e.what());
    }
    read(o, "dir", c.cache.dir, w);
  }
  try {
    validate(c.voting);
    validate(c.openai);
  } catch (const ConfigError& e) {
    throw ConfigError(where + ": " + e.what());
  }
  return c;
}

LlmConfig load_llm_config(const std::string& path) {
  json j;
  try {
    j = json::parse(core::read_text_file(path));
  } catch (const json::parse_error& e) {
    throw ConfigError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  } catch (const core::IoError& e) {
    throw ConfigError(e.what());
  }
  return llm_config_from_json(j, path);
}

json to_json(const LlmConfig& c) {
  return {{"backend", to_string(c.backend)},
          {"strategy", to_string(c.voting.strategy)},
          {"votes", c.voting.votes},
          {"answer_retries", c.voting.answer_retries},
          {"temperature", c.voting.sampling.temperature},
          {"top_p", c.voting.sampling.top_p},
          {"max_tokens", c.voting.sampling.max_tokens == 0 ? json("auto") : json(c.voting.sampling.max_tokens)},
          {"max_tokens_limit", c.voting.max_tokens_limit},
          {"json_mode", c.voting.sampling.json_mode},
          {"seed", c.voting.seed},
          {"knowledge_base", c.knowledge_base.empty() ? "embedded" : c.knowledge_base},
          {"openai",
           {{"base_url", c.openai.base_url},
            {"model", c.openai.model},
            {"api_key_env", c.openai.api_key_env},
            {"concurrency", c.openai.concurrency},
            {"max_retries", c.openai.max_retries},
            {"request_timeout_ms", c.openai.request_timeout_ms}}},
          {"cache", {{"mode", to_string(c.cache.mode)}, {"dir", c.cache.dir}}}};
}

LlmConfig apply(LlmConfig c, const LlmOverrides& o) {
  if (o.backend) c.backend = parse_backend(*o.backend);
  if (o.strategy) c.voting.strategy = parse_strategy(*o.strategy);
  if (o.votes) c.voting.votes = *o.votes;
  if (o.cache_mode) c.cache.mode = parse_cache_mode(*o.cache_mode);
  if (o.cache_dir) c.cache.dir = *o.cache_dir;
  if (o.base_url) c.openai.base_url = *o.base_url;
  if (o.model) c.openai.model = *o.model;
  validate(c.voting);
  validate(c.openai);
  return c;
}

std::unique_ptr<ConstraintSynthesizer> make_synthesizer(const LlmConfig& c) {
  if (c.backend == BackendKind::kOffline) return make_offline(c);
  std::shared_ptr<ChatClient> client;
  if (c.cache.mode == CacheMode::kReplay)
    client = std::make_shared<CachingChatClient>(nullptr, c.openai.model, c.cache);
  else if (c.cache.mode == CacheMode::kRecord)
    client = std::make_shared<CachingChatClient>(std::make_unique<OpenAiClient>(c.openai), c.openai.model, c.cache);
  else
    client = std::make_shared<OpenAiClient>(c.openai);
  return std::make_unique<LlmSynthesizer>(client, c.voting);
}

}  // namespace semsafe::llm
