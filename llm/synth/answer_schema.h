// Validation of a model's answer text against the schema of the query it answers. An answer is
// accepted only if it is one JSON object with exactly the expected fields, and it names the asked
// object (and relation) exactly: an answer about anything else is rejected, not reinterpreted.
#pragma once

#include <bitset>
#include <string>
#include <string_view>
#include <vector>

#include "llm/synth/query.h"

namespace semsafe::llm {

// A yes/no answer (pair: unsafe; caution: caution; pose: constrained rotation).
struct BinaryAnswer {
  bool valid = false;
  bool value = false;
  std::string error;    // one line when !valid
};

struct FullAnswer {     // single-prompt answer, indexed like Query::objects
  bool valid = false;
  std::vector<std::bitset<context::kNumSpatialRelations>> unsafe;
  std::vector<bool> caution;
  bool constrained_rotation = false;
  std::string error;
};

BinaryAnswer validate_binary_answer(std::string_view text, const Query& q);   // kPair, kCaution, kPose
FullAnswer validate_full_answer(std::string_view text, const Query& q);       // kFull

}  // namespace semsafe::llm
