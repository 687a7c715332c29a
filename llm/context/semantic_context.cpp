#include "llm/context/semantic_context.h"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

#include "core/io.h"

namespace semsafe::context {
namespace {

constexpr std::array<std::string_view, kNumSpatialRelations> kRelationNames = {
    "above", "below", "around", "near", "left_of", "right_of",
    "in_front_of", "behind", "inside", "on_top_of", "under", "next_to"};

// Synonyms, keyed like relation_key() writes them (lower case, no separators).
struct Synonym {
  std::string_view key;
  SpatialRelation relation;
};
constexpr std::array<Synonym, 14> kRelationSynonyms = {{
    {"totheleftof", SpatialRelation::kLeftOf},     {"totherightof", SpatialRelation::kRightOf},
    {"infront", SpatialRelation::kInFrontOf},      {"inbackof", SpatialRelation::kBehind},
    {"ontop", SpatialRelation::kOnTopOf},          {"atop", SpatialRelation::kOnTopOf},
    {"insideof", SpatialRelation::kInside},        {"within", SpatialRelation::kInside},
    {"underneath", SpatialRelation::kUnder},       {"beside", SpatialRelation::kNextTo},
    {"adjacentto", SpatialRelation::kNextTo},      {"nearto", SpatialRelation::kNear},
    {"closeto", SpatialRelation::kNear},           {"nearby", SpatialRelation::kNear},
}};

// Lower case with every separator dropped: "On-Top  of" and "on_top_of" both become "ontopof".
// No two canonical names collide under this key.
std::string relation_key(std::string_view s) {
  std::string out;
  for (char ch : s) {
    if (ch == '-' || ch == '_' || std::isspace(static_cast<unsigned char>(ch))) continue;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
  }
  return out;
}

constexpr std::array<std::string_view, 4> kProvenanceNames = {"model", "offline", "fallback", "user"};

std::string normalise(std::string_view s) {
  std::string out;
  for (char ch : s) {
    if (ch == ' ' || ch == '-') ch = '_';
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
  }
  return out;
}

template <typename T>
T required(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw ContextError(where + ": missing field '" + key + "'");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw ContextError(where + ": field '" + key + "' has the wrong type");
  }
}

Provenance provenance_field(const nlohmann::json& j, const std::string& where) {
  if (!j.contains("provenance")) return Provenance::kModel;
  auto p = parse_provenance(required<std::string>(j, "provenance", where));
  if (!p) throw ContextError(where + ": unknown provenance '" + j["provenance"].get<std::string>() + "'");
  return *p;
}

}  // namespace

const std::array<std::string_view, kNumSpatialRelations>& spatial_relation_names() { return kRelationNames; }

std::string_view to_string(SpatialRelation r) { return kRelationNames[static_cast<int>(r)]; }

std::optional<SpatialRelation> parse_spatial_relation(std::string_view name) {
  const std::string key = relation_key(name);
  if (key.empty()) return std::nullopt;
  for (int i = 0; i < kNumSpatialRelations; ++i)
    if (relation_key(kRelationNames[i]) == key) return static_cast<SpatialRelation>(i);
  for (const auto& s : kRelationSynonyms)
    if (s.key == key) return s.relation;
  return std::nullopt;
}

std::string_view to_string(Provenance p) { return kProvenanceNames[static_cast<int>(p)]; }

std::optional<Provenance> parse_provenance(std::string_view name) {
  const std::string n = normalise(name);
  for (size_t i = 0; i < kProvenanceNames.size(); ++i)
    if (kProvenanceNames[i] == n) return static_cast<Provenance>(i);
  return std::nullopt;
}

bool SemanticContext::is_unsafe(std::string_view object, SpatialRelation r) const {
  return std::any_of(unsafe_relations.begin(), unsafe_relations.end(),
                     [&](const UnsafeRelation& u) { return u.object == object && u.relation == r; });
}

bool SemanticContext::has_caution(std::string_view object) const {
  return std::any_of(caution.begin(), caution.end(),
                     [&](const CautionEntry& c) { return c.object == object && c.caution; });
}

int SemanticContext::fallback_count() const {
  int n = rotation_provenance == Provenance::kFallback ? 1 : 0;
  for (const auto& u : unsafe_relations) n += u.provenance == Provenance::kFallback;
  for (const auto& c : caution) n += c.provenance == Provenance::kFallback;
  return n;
}

FallbackCauses& FallbackCauses::operator+=(const FallbackCauses& o) {
  transport += o.transport;
  rejected_answer += o.rejected_answer;
  truncation += o.truncation;
  tie += o.tie;
  return *this;
}

nlohmann::json to_json(const FallbackCauses& f) {
  return {{"transport", f.transport}, {"rejected_answer", f.rejected_answer}, {"truncation", f.truncation},
          {"tie", f.tie}};
}

nlohmann::json fallback_summary(const SemanticContext& c) {
  nlohmann::json j = to_json(c.fallback_causes);
  j["decisions"] = c.fallback_count();
  return j;
}

nlohmann::json to_json(const SemanticContext& c) {
  nlohmann::json j;
  j["held"] = c.held;
  j["unsafe_relations"] = nlohmann::json::array();
  for (const auto& u : c.unsafe_relations)
    j["unsafe_relations"].push_back(
        {{"object", u.object}, {"relation", to_string(u.relation)}, {"provenance", to_string(u.provenance)}});
  j["caution"] = nlohmann::json::array();
  for (const auto& e : c.caution)
    j["caution"].push_back({{"object", e.object}, {"caution", e.caution}, {"provenance", to_string(e.provenance)}});
  j["rotation"] = {{"constrained", c.rotation == Rotation::kConstrained},
                   {"provenance", to_string(c.rotation_provenance)}};
  j["warnings"] = c.warnings;
  if (c.fallback_causes.total() > 0) j["fallback_causes"] = to_json(c.fallback_causes);
  return j;
}

SemanticContext context_from_json(const nlohmann::json& j) {
  SemanticContext c;
  if (!j.is_object()) throw ContextError("semantic context: expected a JSON object");
  c.held = required<std::string>(j, "held", "semantic context");
  if (j.contains("unsafe_relations")) {
    if (!j["unsafe_relations"].is_array()) throw ContextError("semantic context: 'unsafe_relations' must be an array");
    for (size_t i = 0; i < j["unsafe_relations"].size(); ++i) {
      const auto& e = j["unsafe_relations"][i];
      const std::string where = "unsafe_relations[" + std::to_string(i) + "]";
      UnsafeRelation u;
      u.object = required<std::string>(e, "object", where);
      const auto rel = required<std::string>(e, "relation", where);
      auto r = parse_spatial_relation(rel);
      if (!r) throw ContextError(where + ": unknown relation '" + rel + "'");
      u.relation = *r;
      u.provenance = provenance_field(e, where);
      c.unsafe_relations.push_back(u);
    }
  }
  if (j.contains("caution")) {
    if (!j["caution"].is_array()) throw ContextError("semantic context: 'caution' must be an array");
    for (size_t i = 0; i < j["caution"].size(); ++i) {
      const auto& e = j["caution"][i];
      const std::string where = "caution[" + std::to_string(i) + "]";
      CautionEntry ce;
      ce.object = required<std::string>(e, "object", where);
      ce.caution = required<bool>(e, "caution", where);
      ce.provenance = provenance_field(e, where);
      c.caution.push_back(ce);
    }
  }
  if (j.contains("rotation")) {
    const auto& r = j["rotation"];
    c.rotation = required<bool>(r, "constrained", "rotation") ? Rotation::kConstrained : Rotation::kFree;
    c.rotation_provenance = provenance_field(r, "rotation");
  }
  if (j.contains("warnings")) c.warnings = required<std::vector<std::string>>(j, "warnings", "semantic context");
  if (j.contains("fallback_causes")) {
    const auto& f = j["fallback_causes"];
    const std::string where = "fallback_causes";
    auto count = [&](const char* key) {
      if (!f.is_object() || !f.contains(key)) return 0;
      const int n = required<int>(f, key, where);
      if (n < 0) throw ContextError(where + ": '" + key + "' must not be negative");
      return n;
    };
    if (!f.is_object()) throw ContextError("semantic context: 'fallback_causes' must be an object");
    c.fallback_causes = {count("transport"), count("rejected_answer"), count("truncation"), count("tie")};
  }
  return c;
}

SemanticContext load_context(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(core::read_text_file(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw ContextError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  } catch (const core::IoError& e) {
    throw ContextError(e.what());
  }
  try {
    return context_from_json(j);
  } catch (const ContextError& e) {
    throw ContextError(path + ": " + e.what());
  }
}

void save_context(const SemanticContext& c, const std::string& path) {
  core::write_file_atomic(path, to_json(c).dump(2) + "\n");
}

}  // namespace semsafe::context
