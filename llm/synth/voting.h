// Majority voting over k sampled answers to one yes/no question. A "no" (safe, no caution, free
// rotation) needs a strict majority of all k votes asked; so do "yes" decisions from the model.
// Anything else (a tie, too many failed votes) is decided conservatively as "yes" and marked
// kFallback, so a failing or undecided model can only add constraints, never remove them.
#pragma once

#include <string>

#include "llm/context/semantic_context.h"

namespace semsafe::llm {

struct VoteTally {
  int yes = 0;      // unsafe / caution / constrained
  int no = 0;
  int failed = 0;   // no valid answer after retries (transport failure or invalid answer)
};

struct VoteDecision {
  bool value = true;
  context::Provenance provenance = context::Provenance::kFallback;
};

// votes_asked = k >= 1; tally counts must add up to at most k.
VoteDecision decide(const VoteTally& t, int votes_asked);

// "2 yes, 1 no, 2 failed of 5"
std::string describe(const VoteTally& t, int votes_asked);

}  // namespace semsafe::llm
