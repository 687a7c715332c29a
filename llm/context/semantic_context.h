// SemanticContext S(o) = S_r ∪ S_b ∪ S_T of the paper (section IV-B): what the LLM (or the offline
// reasoner) says about the held object o in one scene, and what the filter turns into constraints.
// This is the one exchange format between llm/ (producer) and filter/ (consumer); its JSON form is
// documented in README.md ("Semantic context JSON").
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace semsafe::context {

// The twelve spatial relations of the filter. Their regions are defined once, in
// llm/context/relation_geometry.h (src/envelopes/spatial_relations.h makes envelopes of them).
enum class SpatialRelation {
  kAbove, kBelow, kAround, kNear, kLeftOf, kRightOf,
  kInFrontOf, kBehind, kInside, kOnTopOf, kUnder, kNextTo,
};
inline constexpr int kNumSpatialRelations = 12;

// Canonical snake_case names, in enum order: "above", "below", ..., "next_to".
const std::array<std::string_view, kNumSpatialRelations>& spatial_relation_names();
std::string_view to_string(SpatialRelation r);
// The one relation vocabulary of every path that reads a relation name (model answers of both
// prompting strategies, context files, the dataset). Letter case, surrounding white space and the
// separators between words (underscores, spaces, hyphens, none at all) do not matter, so
// "next to", "On-Top-Of", "leftOf" and "in_front_of" are all read. Besides the canonical names it
// accepts these synonyms, each of which has only one meaning among the twelve regions:
//   to the left of -> left_of      to the right of -> right_of     in front -> in_front_of
//   in back of -> behind           on top, atop, ontop of -> on_top_of
//   inside of, within -> inside    underneath -> under             beside, adjacent to -> next_to
//   near to, close to, nearby -> near
// Words that could mean more than one region ("over", "beneath", "on", "by") are not accepted.
// Returns nullopt for anything else.
std::optional<SpatialRelation> parse_spatial_relation(std::string_view name);

// Where a decision came from. kFallback marks the conservative answer used when the model failed
// (server down, malformed answer, no majority); consumers must treat it as binding.
enum class Provenance { kModel, kOffline, kFallback, kUser };
std::string_view to_string(Provenance p);
std::optional<Provenance> parse_provenance(std::string_view name);

struct UnsafeRelation {            // one (l_i, r_i) of S_r(o)
  std::string object;              // scene label l_i, e.g. "laptop"
  SpatialRelation relation;
  Provenance provenance = Provenance::kModel;
};

struct CautionEntry {              // one (l_i, b_i) of S_b(o)
  std::string object;
  bool caution = false;
  Provenance provenance = Provenance::kModel;
};

enum class Rotation { kFree, kConstrained };   // S_T(o)

// Why the decisions marked kFallback fell back, one count per decision, as the LLM synthesiser
// saw it (a context from elsewhere has all zero). The causes, by what the failed votes of the
// decision met most: no answer from the server (connection, timeout, HTTP status, no choices),
// answers that failed the answer schema, answers cut off at the token budget; or, with every
// vote answered, no strict majority (a tie).
struct FallbackCauses {
  int transport = 0;
  int rejected_answer = 0;
  int truncation = 0;
  int tie = 0;
  int total() const { return transport + rejected_answer + truncation + tie; }
  FallbackCauses& operator+=(const FallbackCauses& o);
};
nlohmann::json to_json(const FallbackCauses& f);   // {"transport": n, "rejected_answer": n, ...}

struct SemanticContext {
  std::string held;                            // manipulated object o, "" or "none" for empty-handed
  std::vector<UnsafeRelation> unsafe_relations;
  std::vector<CautionEntry> caution;
  Rotation rotation = Rotation::kFree;
  Provenance rotation_provenance = Provenance::kModel;
  std::vector<std::string> warnings;           // e.g. names of queries answered by fallback
  FallbackCauses fallback_causes;              // written as "fallback_causes" when any is counted

  bool is_unsafe(std::string_view object, SpatialRelation r) const;
  // Caution for an object; an object the context does not mention gets no caution.
  bool has_caution(std::string_view object) const;
  int fallback_count() const;                  // entries whose provenance is kFallback
};

// {"decisions": fallback_count(), "transport": n, "rejected_answer": n, "truncation": n, "tie": n}:
// the figures run summaries report.
nlohmann::json fallback_summary(const SemanticContext& c);

// JSON round trip. from_json throws ContextError with a one-line message naming the field.
struct ContextError : std::runtime_error { using std::runtime_error::runtime_error; };
nlohmann::json to_json(const SemanticContext& c);
SemanticContext context_from_json(const nlohmann::json& j);
// File I/O: load throws ContextError naming the path; save writes atomically (temp file + rename).
SemanticContext load_context(const std::string& path);
void save_context(const SemanticContext& c, const std::string& path);

}  // namespace semsafe::context
