// Chat-completions client for any OpenAI-compatible server (OpenAI, vLLM, llama.cpp, Ollama, ...)
// over libcurl. One batch runs with up to `concurrency` requests in flight (curl multi); failed
// requests are retried with jittered exponential backoff; a server's Retry-After is a lower bound
// with that backoff added on top, so that many waiting requests do not return in one burst. The
// jitter comes from the client's own generator seeded by jitter_seed. The API key is read only
// from an environment variable, sent only in the Authorization header, and never logged.
#pragma once

#include <cstdint>
#include <ctime>
#include <optional>
#include <random>
#include <string>
#include <string_view>

#include "llm/synth/chat_client.h"

namespace semsafe::llm {

struct OpenAiConfig {
  std::string base_url = "https://api.openai.com/v1";   // POSTs to <base_url>/chat/completions
  std::string model = "gpt-4o";
  std::string api_key_env = "OPENAI_API_KEY";            // name of the variable, never the key
  long connect_timeout_ms = 5000;
  long request_timeout_ms = 60000;   // whole request, per attempt
  int max_retries = 3;               // attempts = 1 + max_retries, for retryable failures only
  long backoff_initial_ms = 500;     // doubles per attempt, jittered, capped at backoff_max_ms
  long backoff_max_ms = 30000;
  long retry_after_max_ms = 60000;   // a server's Retry-After is honoured up to this
  std::uint64_t jitter_seed = 0x5e3a5afeULL;   // seeds the backoff jitter (no global RNG)
  int concurrency = 16;              // requests in flight at once
  bool send_seed = true;             // send the per-sample seed (servers that honour it replay)
};

// Throws ConfigError naming the field for an unusable configuration.
void validate(const OpenAiConfig& c);

struct OpenAiClientStats {   // accumulated over the client's lifetime
  long requests = 0;         // CompletionRequests handled
  long http_attempts = 0;
  long retries = 0;
  long failed = 0;           // requests that ended without an answer
  int max_in_flight = 0;
};

class OpenAiClient : public ChatClient {
 public:
  explicit OpenAiClient(OpenAiConfig config);
  std::vector<CompletionResult> complete(const std::vector<CompletionRequest>& requests) override;
  std::string model() const override { return config_.model; }
  const OpenAiClientStats& stats() const { return stats_; }
  bool has_api_key() const { return !api_key_.empty(); }

 private:
  std::string scrub(std::string text) const;   // removes the key from any text leaving the client

  OpenAiConfig config_;
  std::string api_key_;
  std::mt19937_64 jitter_rng_;
  OpenAiClientStats stats_;
};

// The JSON body of one chat-completions request.
std::string chat_request_body(const CompletionRequest& r, const std::string& model, bool send_seed);

struct ParsedChatResponse {
  bool ok = false;
  std::string content;
  std::string finish_reason;   // "" when the server gave none
  std::string error;
};
// Extracts choices[0].message.content and finish_reason; any other shape is an error naming what
// is wrong. A null or absent content with finish_reason "length" (the budget was spent before any
// text, as reasoning models do) is an empty, truncated answer rather than an error.
ParsedChatResponse parse_chat_response(std::string_view body);

// The wait before retry `attempt` (1-based): the jittered exponential backoff (uniform in [0.5, 1]
// of backoff_initial_ms * 2^(attempt-1), capped at backoff_max_ms), plus the server's Retry-After
// (capped at retry_after_max_ms) when it sent one: never earlier than the server asked.
long retry_delay_ms(const OpenAiConfig& c, int attempt, std::optional<long> retry_after_ms, std::mt19937_64& rng);

// Retry-After: delay-seconds (fractions accepted) or an HTTP-date; nullopt if unparsable.
std::optional<long> parse_retry_after_ms(std::string_view value, std::time_t now_epoch_s);

// 408, 409, 425, 429 and 5xx except 501 are worth retrying; other statuses are final.
bool is_retryable_status(long http_status);

}  // namespace semsafe::llm
