#include "llm/synth/query.h"

#include <nlohmann/json.hpp>

namespace semsafe::llm {

std::string json_quote(const std::string& s) {
  // ensure_ascii escapes every non-ASCII character; replace keeps invalid UTF-8 from throwing.
  return nlohmann::json(s).dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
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
