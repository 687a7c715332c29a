// One question asked of a model about a held object: a single (scene object, relation) pair, the
// caution for one scene object, the pose constraint, or (single-prompt strategy) the whole S(o).
#pragma once

#include <string>
#include <vector>

#include "llm/context/semantic_context.h"

namespace semsafe::llm {

enum class QueryKind { kPair, kCaution, kPose, kFull };

struct Query {
  QueryKind kind = QueryKind::kPair;
  std::string held;                                              // manipulated object o
  std::string object;                                            // kPair, kCaution: scene label
  context::SpatialRelation relation = context::SpatialRelation::kAbove;   // kPair
  std::vector<std::string> objects;                              // kFull: every scene label
  std::string scene_description;                                 // user's text; may be empty
};

// For warnings and errors, with labels JSON-quoted so that a hostile label cannot forge the
// message's structure: pair(held="cup of water", object="laptop", relation=above).
std::string describe(const Query& q);

// A token budget that a correct answer to q fits in with room to spare: the schema's fields, one
// short reason, every relation name for every scene object of a full query, and the labels
// copied back, at a cautious 2 characters per token (JSON tokenises at 3 to 4). Grows linearly
// with the number of objects: a single prompt over a 17-object scene gets about 1 800 tokens.
int expected_answer_tokens(const Query& q);

// Quotes a string as a JSON string literal (escapes quotes, backslashes, control characters and
// non-ASCII bytes), the one way labels enter prompts and messages.
std::string json_quote(const std::string& s);

}  // namespace semsafe::llm
