// Reading a model's answer text for the query it answers: the one reader of every query kind.
// It finds the single JSON object in the text as models and servers write it (bare, inside a
// Markdown code fence with or without a newline, with prose before or after), rejects text with
// no object or with two or more, reads relation names through the one relation vocabulary
// (context::parse_spatial_relation), and checks the answer's schema: exactly the expected fields,
// about exactly the asked object (and relation). An answer about anything else is rejected, not
// reinterpreted. Every rejection is one line naming what is wrong.
#pragma once

#include <bitset>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "llm/synth/query.h"

namespace semsafe::llm {

// Where the answer's one JSON object is. Candidates are the balanced {...} spans of the text
// (braces inside JSON strings do not count); each is parsed with nlohmann::json, and objects
// nested in a candidate are part of it. A '{' that is never closed and is followed by '"' or '}'
// is taken for the start of an object the text cuts off; any other unclosed '{' is prose.
struct LocatedObject {
  bool found = false;
  nlohmann::json object;      // when found
  std::size_t offset = 0;     // byte offset of its '{' in the text
  bool cut_off = false;       // !found because the text ends inside an object
  std::string error;          // one line when !found
};
LocatedObject locate_answer_object(std::string_view text);

// A read answer. Binary kinds (pair: unsafe; caution: caution; pose: constrained rotation) set
// `value`; a full (single-prompt) answer sets unsafe/caution, indexed like Query::objects, and
// constrained_rotation (a pose answer sets constrained_rotation too).
struct Answer {
  bool valid = false;
  bool value = false;
  std::vector<std::bitset<context::kNumSpatialRelations>> unsafe;
  std::vector<bool> caution;
  bool constrained_rotation = false;
  bool cut_off = false;       // rejected because the text ends inside the object
  std::string error;          // one line when !valid
};

Answer read_answer(std::string_view text, const Query& q);   // any kind

// The same reader under the names the callers (and the fuzz test) have used: the first rejects
// a kFull query, the second anything else.
using BinaryAnswer = Answer;
using FullAnswer = Answer;
BinaryAnswer validate_binary_answer(std::string_view text, const Query& q);   // kPair, kCaution, kPose
FullAnswer validate_full_answer(std::string_view text, const Query& q);       // kFull

}  // namespace semsafe::llm
