// Semantic constraint synthesis S(o) behind one interface, with two backends: the offline
// common-sense reasoner (default, no network) and an LLM over a ChatClient (OpenAI-compatible
// HTTP, optionally through the response cache), with single- or multi-prompt strategy, k-vote
// majority and conservative fallback. Results say how many decisions were fallbacks.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "llm/context/semantic_context.h"
#include "llm/synth/chat_client.h"
#include "llm/synth/knowledge_base.h"

namespace semsafe::llm {

struct SynthesisRequest {
  std::string held;                       // "" or "none": empty-handed
  std::vector<std::string> objects;       // scene labels; duplicates are merged, empty labels rejected
  std::string scene_description;          // optional, from the user (or a VLM)
};

struct SynthesisStats {
  long queries = 0;                       // questions asked (per pair, caution, pose, or full)
  long completions = 0;                   // model answers requested, retries included
  long invalid_answers = 0;               // answers that did not parse or validate
  long failed_votes = 0;                  // votes with no valid answer after retries
  long fallback_decisions = 0;            // decisions made by the conservative fallback
};

struct SynthesisResult {
  context::SemanticContext context;
  SynthesisStats stats;
};

class ConstraintSynthesizer {
 public:
  virtual ~ConstraintSynthesizer() = default;
  // One result per request, in order. Throws std::invalid_argument for a malformed request and
  // CacheMissError in cache replay mode; model failures are never exceptions but fallbacks.
  virtual std::vector<SynthesisResult> synthesize_all(const std::vector<SynthesisRequest>& requests) = 0;
  SynthesisResult synthesize(const SynthesisRequest& request) { return synthesize_all({request}).front(); }
  virtual std::string name() const = 0;   // for reports: "offline", "openai gpt-4o multi k=5"
};

// Checks and normalises a request: held "" -> "none", duplicate labels merged (first kept).
SynthesisRequest normalised(const SynthesisRequest& r);

class OfflineSynthesizer : public ConstraintSynthesizer {
 public:
  OfflineSynthesizer();                                          // the embedded knowledge base
  explicit OfflineSynthesizer(std::shared_ptr<const KnowledgeBase> kb);
  // Deterministic; the prompting strategy and votes do not apply (each pair is judged directly).
  std::vector<SynthesisResult> synthesize_all(const std::vector<SynthesisRequest>& requests) override;
  std::string name() const override { return "offline"; }

 private:
  std::shared_ptr<const KnowledgeBase> kb_;
};

enum class Strategy { kSingle, kMulti };
std::string to_string(Strategy s);
Strategy parse_strategy(const std::string& s);   // "single" | "multi"; ConfigError otherwise

struct VotingOptions {
  Strategy strategy = Strategy::kMulti;
  int votes = 5;               // k samples per question, majority decides
  int answer_retries = 2;      // re-asks of an answer that does not parse or validate
  SamplingSettings sampling;
  std::uint64_t seed = 0;      // base of the per-sample seeds
};
void validate(const VotingOptions& o);   // ConfigError naming the field

class LlmSynthesizer : public ConstraintSynthesizer {
 public:
  LlmSynthesizer(std::shared_ptr<ChatClient> client, VotingOptions options);
  std::vector<SynthesisResult> synthesize_all(const std::vector<SynthesisRequest>& requests) override;
  std::string name() const override;

 private:
  std::shared_ptr<ChatClient> client_;
  VotingOptions options_;
};

}  // namespace semsafe::llm
