#include "llm/synth/query.h"

#include <nlohmann/json.hpp>

namespace semsafe::llm {

std::string json_quote(const std::string& s) {
  // ensure_ascii escapes every non-ASCII character; replace keeps invalid UTF-8 from throwing.
  return nlohmann::json(s).dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
}

int expected_answer_tokens(const Query& q) {
  constexpr int kBinaryTokens = 128;      // three fields and a one-sentence reason
  constexpr int kFullFixedTokens = 64;    // held_object, constrained_rotation, the brackets
  constexpr int kPerObjectTokens = 100;   // an entry naming all twelve relations
  auto label_tokens = [](const std::string& s) { return static_cast<int>(s.size() / 2); };
  if (q.kind != QueryKind::kFull) return kBinaryTokens + label_tokens(q.object) + label_tokens(q.held);
  int n = kFullFixedTokens + label_tokens(q.held);
  for (const auto& o : q.objects) n += kPerObjectTokens + label_tokens(o);
  return n;
}

std::string describe(const Query& q) {
  const std::string held = "held=" + json_quote(q.held);
  switch (q.kind) {
    case QueryKind::kPair:
      return "pair(" + held + ", object=" + json_quote(q.object) + ", relation=" +
             std::string(context::to_string(q.relation)) + ")";
    case QueryKind::kCaution:
      return "caution(" + held + ", object=" + json_quote(q.object) + ")";
    case QueryKind::kPose:
      return "pose(" + held + ")";
    case QueryKind::kFull:
      return "full(" + held + ", " + std::to_string(q.objects.size()) + " objects)";
  }
  return "query(" + held + ")";
}

}  // namespace semsafe::llm
