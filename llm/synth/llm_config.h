// Configuration of semantic constraint synthesis (which backend, strategy, votes, the OpenAI
// client, the response cache) from a JSON file and command-line overrides, and the factory that
// builds the configured synthesizer. The API key is never configuration: only the name of the
// environment variable holding it is.
#pragma once

#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "llm/synth/openai_client.h"
#include "llm/synth/response_cache.h"
#include "llm/synth/synthesizer.h"

namespace semsafe::llm {

enum class BackendKind { kOffline, kOpenAi };
std::string to_string(BackendKind b);
BackendKind parse_backend(const std::string& s);   // "offline" | "openai"

struct LlmConfig {
  BackendKind backend = BackendKind::kOffline;
  VotingOptions voting;
  OpenAiConfig openai;
  CacheConfig cache;
  std::string knowledge_base;   // path; "" = the copy embedded in the library
};

// Keys (all optional): backend, strategy, votes, answer_retries, temperature, top_p, max_tokens
// (a number, or "auto"/0 for the expected answer size), max_tokens_limit, json_mode, seed,
// knowledge_base, openai{base_url, model, api_key_env, connect_timeout_ms, request_timeout_ms,
// max_retries, backoff_initial_ms, backoff_max_ms, retry_after_max_ms, jitter_seed, concurrency,
// send_seed}, cache{mode, dir}. Unknown keys and any "api_key" are errors.
LlmConfig llm_config_from_json(const nlohmann::json& j, const std::string& where);
LlmConfig load_llm_config(const std::string& path);   // ConfigError naming the file and key
nlohmann::json to_json(const LlmConfig& c);           // for result files (no secrets exist to leak)

struct LlmOverrides {            // command-line flags; unset fields keep the file's value
  std::optional<std::string> backend, strategy, cache_mode, cache_dir, base_url, model;
  std::optional<int> votes;
};
LlmConfig apply(LlmConfig c, const LlmOverrides& o);

// The configured synthesizer. Replay mode builds no HTTP client at all.
std::unique_ptr<ConstraintSynthesizer> make_synthesizer(const LlmConfig& c);

}  // namespace semsafe::llm
