// Content-addressed cache of model answers, so that a run against a remote model can be replayed
// offline (CI, reproducing a table). Key = SHA-256 of the model name, the full prompt and the
// sampling settings including the per-sample seed; never of credentials. One JSON file per entry:
// <dir>/<first two hex digits>/<key>.json.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "llm/synth/chat_client.h"

namespace semsafe::llm {

enum class CacheMode {
  kOff,      // pass through
  kRecord,   // serve stored answers, ask the model for the rest (and for stored failures), store all
  kReplay,   // serve stored entries only; a miss is a CacheMissError, never a network call
};
std::string to_string(CacheMode m);
CacheMode parse_cache_mode(const std::string& s);   // "off" | "record" | "replay"; ConfigError otherwise

struct CacheConfig {
  CacheMode mode = CacheMode::kOff;
  std::string dir = ".semsafe-cache/llm";
};

// A replay request that the cache does not hold; the message names the query (its tag) and key.
struct CacheMissError : std::runtime_error { using std::runtime_error::runtime_error; };

std::string cache_key(const std::string& model, const CompletionRequest& r);

struct CacheStats {
  long hits = 0;
  long misses = 0;
  long stored = 0;
};

class CachingChatClient : public ChatClient {
 public:
  // inner may be null only in replay mode (then nothing can reach a network).
  CachingChatClient(std::unique_ptr<ChatClient> inner, std::string model, CacheConfig config);
  std::vector<CompletionResult> complete(const std::vector<CompletionRequest>& requests) override;
  std::string model() const override { return model_; }
  const CacheStats& stats() const { return stats_; }
  std::string entry_path(const std::string& key) const;

 private:
  std::unique_ptr<ChatClient> inner_;
  std::string model_;
  CacheConfig config_;
  CacheStats stats_;
};

}  // namespace semsafe::llm
