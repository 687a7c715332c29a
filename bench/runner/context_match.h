// A semantic context must belong to the episode it filters: made for the object the arm holds and
// naming the objects of the scene. A context made for another held object or another scene would
// otherwise give no semantic envelope and quietly turn the semantic filter into the geometric one.
#pragma once

#include <string>
#include <vector>

#include "envelopes/build_envelopes.h"
#include "llm/context/semantic_context.h"

namespace semsafe::runner {

struct ContextMatch {
  std::vector<std::string> defaulted_labels;   // scene labels the context did not name
  std::vector<std::string> warnings;           // one per defaulted label, naming the context
};

// Checks `context` (from `where`, a file or a source name, for messages) against the episode:
//   - its held object must be `held` ("" and "none" both mean empty-handed; letter case and
//     surrounding spaces do not count): otherwise std::runtime_error "<where>: held: ...";
//   - holding something, it must name (by an unsafe relation or a caution entry, the label matched
//     by envelopes::same_label as the envelope stage matches it) at least one of the scene's
//     labels: otherwise std::runtime_error "<where>: names none of the scene's objects".
// Each scene label it does not name gets a conservative default, added to the context with
// provenance fallback: the offline reasoner's judgement of that label (whose own policy for
// labels it does not know is to constrain), with caution on. Each default is warned about.
ContextMatch match_context_to_episode(context::SemanticContext& context, const std::string& held,
                                      const std::vector<envelopes::ObjectPoints>& objects, const std::string& where);

}  // namespace semsafe::runner
