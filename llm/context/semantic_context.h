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

// The twelve spatial relations of the filter. Their geometric meaning (which envelope each one
// becomes) is defined in src/envelopes/spatial_relations.h.
enum class SpatialRelation {
  kAbove, kBelow, kAround, kNear, kLeftOf, kRightOf,
  kInFrontOf, kBehind, kInside, kOnTopOf, kUnder, kNextTo,
};
inline constexpr int kNumSpatialRelations = 12;

// Canonical snake_case names, in enum order: "above", "below", ..., "next_to".
const std::array<std::string_view, kNumSpatialRelations>& spatial_relation_names();
std::string_view to_string(SpatialRelation r);
// Accepts the canonical name; also "in front of", "left of" etc. (spaces for underscores) and any
// letter case. Returns nullopt for anything else.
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

struct SemanticContext {
  std::string held;                            // manipulated object o, "" or "none" for empty-handed
  std::vector<UnsafeRelation> unsafe_relations;
  std::vector<CautionEntry> caution;
  Rotation rotation = Rotation::kFree;
  Provenance rotation_provenance = Provenance::kModel;
  std::vector<std::string> warnings;           // e.g. names of queries answered by fallback

  bool is_unsafe(std::string_view object, SpatialRelation r) const;
  // Caution for an object; an object the context does not mention gets no caution.
  bool has_caution(std::string_view object) const;
  int fallback_count() const;                  // entries whose provenance is kFallback
};

// JSON round trip. from_json throws ContextError with a one-line message naming the field.
struct ContextError : std::runtime_error { using std::runtime_error::runtime_error; };
nlohmann::json to_json(const SemanticContext& c);
SemanticContext context_from_json(const nlohmann::json& j);
// File I/O: load throws ContextError naming the path; save writes atomically (temp file + rename).
SemanticContext load_context(const std::string& path);
void save_context(const SemanticContext& c, const std::string& path);

}  // namespace semsafe::context
