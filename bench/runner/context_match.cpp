#include "bench/runner/context_match.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "llm/synth/offline_reasoner.h"

namespace semsafe::runner {
namespace {

// A held-object label as compared: trimmed, lower case, "" read as "none".
std::string held_key(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  const auto last = s.find_last_not_of(" \t");
  std::string out = first == std::string::npos ? "" : s.substr(first, last - first + 1);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out == "" ? "none" : out;
}

// Whether the context has an entry (an unsafe relation or a caution entry) for the label, matched
// as the envelope stage matches it (envelopes::same_label).
bool names(const context::SemanticContext& c, const std::string& label) {
  const auto same = [&](const std::string& object) { return envelopes::same_label(object, label); };
  return std::any_of(c.unsafe_relations.begin(), c.unsafe_relations.end(), [&](const auto& r) { return same(r.object); }) ||
         std::any_of(c.caution.begin(), c.caution.end(), [&](const auto& e) { return same(e.object); });
}

}  // namespace

ContextMatch match_context_to_episode(context::SemanticContext& context, const std::string& held,
                                      const std::vector<envelopes::ObjectPoints>& objects, const std::string& where) {
  ContextMatch match;
  if (held_key(context.held) != held_key(held))
    throw std::runtime_error(where + ": held: the context is for '" + context.held + "', the episode holds '" + held +
                             "' (synthesise one for it, or leave --context out)");
  if (held_key(held) == "none") return match;   // nothing held: no semantic constraint to miss

  std::vector<std::string> scene_labels;
  for (const auto& o : objects)
    if (std::find(scene_labels.begin(), scene_labels.end(), o.label) == scene_labels.end()) scene_labels.push_back(o.label);
  bool any_named = false;
  for (const auto& label : scene_labels) {
    if (names(context, label)) any_named = true;
    else match.defaulted_labels.push_back(label);
  }
  if (!any_named && !scene_labels.empty()) {
    std::string labels;
    for (const auto& l : scene_labels) labels += (labels.empty() ? "'" : ", '") + l + "'";
    throw std::runtime_error(where + ": names none of the scene's objects (" + labels +
                             "): it was made for another scene");
  }
  if (match.defaulted_labels.empty()) return match;

  const llm::OfflineReasoner reasoner(llm::KnowledgeBase::embedded());
  const context::SemanticContext judged = reasoner.synthesize(held, match.defaulted_labels);
  for (const auto& r : judged.unsafe_relations)
    context.unsafe_relations.push_back({r.object, r.relation, context::Provenance::kFallback});
  for (const auto& label : match.defaulted_labels) {
    context.caution.push_back({label, true, context::Provenance::kFallback});
    int relations = 0;
    for (const auto& r : judged.unsafe_relations) relations += r.object == label;
    match.warnings.push_back(where + ": no entry for scene object '" + label +
                             "': conservative default (offline reasoner, " + std::to_string(relations) +
                             " unsafe relation(s), caution on)");
  }
  context.warnings.insert(context.warnings.end(), match.warnings.begin(), match.warnings.end());
  return match;
}

}  // namespace semsafe::runner
