#include "llm/synth/voting.h"

#include <stdexcept>

namespace semsafe::llm {

VoteDecision decide(const VoteTally& t, int votes_asked) {
  if (votes_asked < 1 || t.yes < 0 || t.no < 0 || t.failed < 0 || t.yes + t.no + t.failed > votes_asked)
    throw std::invalid_argument("vote tally " + describe(t, votes_asked) + " is inconsistent");
  if (2 * t.no > votes_asked) return {false, context::Provenance::kModel};
  if (2 * t.yes > votes_asked) return {true, context::Provenance::kModel};
  return {true, context::Provenance::kFallback};
}

std::string describe(const VoteTally& t, int votes_asked) {
  return std::to_string(t.yes) + " yes, " + std::to_string(t.no) + " no, " + std::to_string(t.failed) +
         " failed of " + std::to_string(votes_asked);
}

}  // namespace semsafe::llm
