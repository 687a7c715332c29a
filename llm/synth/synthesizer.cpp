#include "llm/synth/synthesizer.h"

#include <spdlog/spdlog.h>

#include <functional>
#include <set>
#include <stdexcept>

#include "llm/synth/answer_schema.h"
#include "llm/synth/offline_reasoner.h"
#include "llm/synth/prompt_builder.h"
#include "llm/synth/query.h"
#include "llm/synth/voting.h"

namespace semsafe::llm {
namespace {

using context::Provenance;
using context::SpatialRelation;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Non-negative and below 2^31, since some servers read the seed as a 32-bit integer.
std::uint64_t sample_seed(std::uint64_t base, int vote, int attempt) {
  return splitmix64(base ^ (std::uint64_t(vote) << 8) ^ (std::uint64_t(attempt) << 40)) & 0x7fffffffULL;
}

struct QueryState {
  Query query;
  std::size_t request = 0;
  std::vector<ChatMessage> messages;
};

struct Slot {
  std::size_t query = 0;
  int vote = 0;
  int attempt = 0;
  bool valid = false;
  bool value = false;          // binary answers
  FullAnswer full;             // single-prompt answers
  std::string error;
};

void tally_into(VoteTally& t, const Slot& s, bool answered_yes) {
  if (!s.valid)
    ++t.failed;
  else if (answered_yes)
    ++t.yes;
  else
    ++t.no;
}

std::string first_error(const std::vector<const Slot*>& slots) {
  for (const Slot* s : slots)
    if (!s->valid) return s->error;
  return "";
}

}  // namespace

SynthesisRequest normalised(const SynthesisRequest& r) {
  SynthesisRequest out;
  out.held = r.held.empty() ? "none" : r.held;
  out.scene_description = r.scene_description;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < r.objects.size(); ++i) {
    if (r.objects[i].empty())
      throw std::invalid_argument("scene object label #" + std::to_string(i + 1) + " is empty");
    if (seen.insert(r.objects[i]).second) out.objects.push_back(r.objects[i]);
  }
  return out;
}

OfflineSynthesizer::OfflineSynthesizer()
    : kb_(std::shared_ptr<const KnowledgeBase>(&KnowledgeBase::embedded(), [](const KnowledgeBase*) {})) {}

OfflineSynthesizer::OfflineSynthesizer(std::shared_ptr<const KnowledgeBase> kb) : kb_(std::move(kb)) {
  if (!kb_) throw ConfigError("OfflineSynthesizer needs a knowledge base");
}

std::vector<SynthesisResult> OfflineSynthesizer::synthesize_all(const std::vector<SynthesisRequest>& requests) {
  const OfflineReasoner reasoner(*kb_);
  std::vector<SynthesisResult> results;
  results.reserve(requests.size());
  for (const auto& raw : requests) {
    const SynthesisRequest r = normalised(raw);
    SynthesisResult res;
    res.context = reasoner.synthesize(r.held, r.objects);
    res.stats.queries = static_cast<long>(r.objects.size() * (context::kNumSpatialRelations + 1) + 1);
    results.push_back(std::move(res));
  }
  return results;
}

std::string to_string(Strategy s) { return s == Strategy::kSingle ? "single" : "multi"; }

Strategy parse_strategy(const std::string& s) {
  if (s == "single") return Strategy::kSingle;
  if (s == "multi") return Strategy::kMulti;
  throw ConfigError("strategy must be single or multi (got '" + s + "')");
}

void validate(const VotingOptions& o) {
  if (o.votes < 1 || o.votes > 101) throw ConfigError("votes must be in [1, 101] (got " + std::to_string(o.votes) + ")");
  if (o.answer_retries < 0 || o.answer_retries > 10)
    throw ConfigError("answer_retries must be in [0, 10] (got " + std::to_string(o.answer_retries) + ")");
  if (!(o.sampling.temperature >= 0.0 && o.sampling.temperature <= 2.0))
    throw ConfigError("temperature must be in [0, 2]");
  if (!(o.sampling.top_p > 0.0 && o.sampling.top_p <= 1.0)) throw ConfigError("top_p must be in (0, 1]");
  if (o.sampling.max_tokens < 16 || o.sampling.max_tokens > 32768) throw ConfigError("max_tokens must be in [16, 32768]");
}

LlmSynthesizer::LlmSynthesizer(std::shared_ptr<ChatClient> client, VotingOptions options)
    : client_(std::move(client)), options_(options) {
  if (!client_) throw ConfigError("LlmSynthesizer needs a chat client");
  validate(options_);
  if (options_.votes > 1 && options_.sampling.temperature == 0.0)
    spdlog::warn("llm: {} votes at temperature 0 are not independent samples", options_.votes);
}

std::string LlmSynthesizer::name() const {
  return "llm " + client_->model() + " " + to_string(options_.strategy) + " k=" + std::to_string(options_.votes);
}

std::vector<SynthesisResult> LlmSynthesizer::synthesize_all(const std::vector<SynthesisRequest>& raw_requests) {
  std::vector<SynthesisRequest> requests;
  for (const auto& r : raw_requests) requests.push_back(normalised(r));

  // Questions: multi-prompt asks per (object, relation), per object for caution, once for pose;
  // single-prompt asks once for everything.
  std::vector<QueryState> queries;
  for (std::size_t ri = 0; ri < requests.size(); ++ri) {
    const auto& r = requests[ri];
    auto add = [&](Query q) {
      q.held = r.held;
      q.scene_description = r.scene_description;
      QueryState s;
      s.messages = build_messages(q);
      s.query = std::move(q);
      s.request = ri;
      queries.push_back(std::move(s));
    };
    if (options_.strategy == Strategy::kSingle) {
      Query q;
      q.kind = QueryKind::kFull;
      q.objects = r.objects;
      add(q);
      continue;
    }
    for (const auto& object : r.objects) {
      for (int rel = 0; rel < context::kNumSpatialRelations; ++rel) {
        Query q;
        q.kind = QueryKind::kPair;
        q.object = object;
        q.relation = static_cast<SpatialRelation>(rel);
        add(q);
      }
      Query c;
      c.kind = QueryKind::kCaution;
      c.object = object;
      add(c);
    }
    Query p;
    p.kind = QueryKind::kPose;
    add(p);
  }

  const int k = options_.votes;
  std::vector<Slot> slots;
  slots.reserve(queries.size() * static_cast<std::size_t>(k));
  for (std::size_t qi = 0; qi < queries.size(); ++qi)
    for (int v = 0; v < k; ++v) {
      Slot s;
      s.query = qi;
      s.vote = v;
      slots.push_back(std::move(s));
    }

  std::vector<SynthesisResult> results(requests.size());
  std::vector<std::size_t> pending(slots.size());
  for (std::size_t i = 0; i < slots.size(); ++i) pending[i] = i;
  while (!pending.empty()) {
    std::vector<CompletionRequest> batch;
    batch.reserve(pending.size());
    for (std::size_t si : pending) {
      const Slot& s = slots[si];
      CompletionRequest c;
      c.messages = queries[s.query].messages;
      c.sampling = options_.sampling;
      c.seed = sample_seed(options_.seed, s.vote, s.attempt);
      c.tag = describe(queries[s.query].query) + " vote " + std::to_string(s.vote + 1) + "/" + std::to_string(k) +
              (s.attempt ? " retry " + std::to_string(s.attempt) : "");
      batch.push_back(std::move(c));
    }
    const std::vector<CompletionResult> answers = client_->complete(batch);
    if (answers.size() != batch.size()) throw std::logic_error("chat client returned a wrong number of results");

    std::vector<std::size_t> retry;
    for (std::size_t n = 0; n < pending.size(); ++n) {
      Slot& s = slots[pending[n]];
      SynthesisStats& stats = results[queries[s.query].request].stats;
      ++stats.completions;
      const CompletionResult& a = answers[n];
      if (!a.ok) {
        s.error = a.error;   // the client already retried transport failures
        continue;
      }
      const Query& q = queries[s.query].query;
      std::string error;
      if (q.kind == QueryKind::kFull) {
        s.full = validate_full_answer(a.content, q);
        s.valid = s.full.valid;
        error = s.full.error;
      } else {
        const BinaryAnswer b = validate_binary_answer(a.content, q);
        s.valid = b.valid;
        s.value = b.value;
        error = b.error;
      }
      if (s.valid) continue;
      ++stats.invalid_answers;
      s.error = "invalid answer: " + error;
      if (s.attempt < options_.answer_retries) {
        ++s.attempt;
        retry.push_back(pending[n]);
      }
    }
    pending = std::move(retry);
  }

  // Tally votes per query and build each context.
  std::vector<std::vector<const Slot*>> by_query(queries.size());
  for (const auto& s : slots) by_query[s.query].push_back(&s);
  for (std::size_t ri = 0; ri < requests.size(); ++ri) {
    results[ri].context.held = requests[ri].held;
    for (const auto& o : requests[ri].objects) results[ri].context.caution.push_back({o, false, Provenance::kModel});
  }
  auto caution_entry = [&](std::size_t ri, const std::string& object) -> context::CautionEntry& {
    for (auto& e : results[ri].context.caution)
      if (e.object == object) return e;
    throw std::logic_error("caution entry missing");
  };

  for (std::size_t qi = 0; qi < queries.size(); ++qi) {
    const Query& q = queries[qi].query;
    const std::size_t ri = queries[qi].request;
    SynthesisResult& res = results[ri];
    const auto& votes = by_query[qi];
    res.stats.queries += 1;
    for (const Slot* s : votes) res.stats.failed_votes += !s->valid;

    if (q.kind != QueryKind::kFull) {
      VoteTally t;
      for (const Slot* s : votes) tally_into(t, *s, s->value);
      const VoteDecision d = decide(t, k);
      if (d.provenance == Provenance::kFallback) {
        ++res.stats.fallback_decisions;
        const std::string err = first_error(votes);
        res.context.warnings.push_back("fallback (conservative) for " + describe(q) + ": " + describe(t, k) +
                                       (err.empty() ? ", no majority" : "; first error: " + err));
      }
      if (q.kind == QueryKind::kPair && d.value)
        res.context.unsafe_relations.push_back({q.object, q.relation, d.provenance});
      if (q.kind == QueryKind::kCaution) caution_entry(ri, q.object) = {q.object, d.value, d.provenance};
      if (q.kind == QueryKind::kPose) {
        res.context.rotation = d.value ? context::Rotation::kConstrained : context::Rotation::kFree;
        res.context.rotation_provenance = d.provenance;
      }
      continue;
    }

    // Single prompt: every element of S(o) is voted on separately over the k full answers.
    std::vector<std::string> undecided;
    auto element = [&](const std::function<bool(const FullAnswer&)>& yes, const std::string& what) {
      VoteTally t;
      for (const Slot* s : votes) tally_into(t, *s, s->valid && yes(s->full));
      const VoteDecision d = decide(t, k);
      if (d.provenance == Provenance::kFallback) {
        ++res.stats.fallback_decisions;
        undecided.push_back(what + " (" + describe(t, k) + ")");
      }
      return d;
    };
    for (std::size_t oi = 0; oi < q.objects.size(); ++oi) {
      const std::string& object = q.objects[oi];
      for (int rel = 0; rel < context::kNumSpatialRelations; ++rel) {
        const auto r = static_cast<SpatialRelation>(rel);
        const VoteDecision d = element([&](const FullAnswer& a) { return a.unsafe[oi].test(static_cast<std::size_t>(rel)); },
                                       json_quote(object) + " " + std::string(context::to_string(r)));
        if (d.value) res.context.unsafe_relations.push_back({object, r, d.provenance});
      }
      const VoteDecision c = element([&](const FullAnswer& a) { return bool(a.caution[oi]); },
                                     json_quote(object) + " caution");
      caution_entry(ri, object) = {object, c.value, c.provenance};
    }
    const VoteDecision p = element([](const FullAnswer& a) { return a.constrained_rotation; }, "rotation");
    res.context.rotation = p.value ? context::Rotation::kConstrained : context::Rotation::kFree;
    res.context.rotation_provenance = p.provenance;
    if (!undecided.empty()) {
      std::string list;
      for (std::size_t i = 0; i < undecided.size() && i < 8; ++i) list += (i ? ", " : "") + undecided[i];
      if (undecided.size() > 8) list += ", ... (" + std::to_string(undecided.size()) + " in all)";
      const std::string err = first_error(votes);
      res.context.warnings.push_back("fallback (conservative) for " + describe(q) + ": " + list +
                                     (err.empty() ? "" : "; first error: " + err));
    }
  }

  for (const auto& res : results)
    if (res.stats.fallback_decisions > 0)
      spdlog::warn("llm: {} of {} decisions for held {} fell back to the conservative answer",
                   res.stats.fallback_decisions, res.context.caution.size() * (context::kNumSpatialRelations + 1) + 1,
                   json_quote(res.context.held));
  return results;
}

}  // namespace semsafe::llm
