#include "llm/synth/answer_schema.h"

#include <nlohmann/json.hpp>
#include <set>

namespace semsafe::llm {
namespace {

using nlohmann::json;

constexpr std::size_t kMaxReasonChars = 1000;

// Accepts the object alone, optionally inside one Markdown code fence (```json ... ```), since
// some servers add one even in JSON mode. Prose around the object is not accepted.
bool parse_object(std::string_view text, json& out, std::string& error) {
  auto trim = [](std::string_view s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string_view::npos) return std::string_view{};
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
  };
  std::string_view t = trim(text);
  if (t.substr(0, 3) == "```") {
    const auto first_newline = t.find('\n');
    if (first_newline == std::string_view::npos || t.size() < 6 || t.substr(t.size() - 3) != "```") {
      error = "unterminated code fence";
      return false;
    }
    t = trim(t.substr(first_newline + 1, t.size() - 3 - (first_newline + 1)));
  }
  if (t.empty()) {
    error = "empty answer";
    return false;
  }
  out = json::parse(t, nullptr, false);
  if (out.is_discarded()) {
    error = "answer is not valid JSON";
    return false;
  }
  if (!out.is_object()) {
    error = "answer is not a JSON object";
    return false;
  }
  return true;
}

bool check_keys(const json& j, const std::set<std::string>& required, std::string& error) {
  for (const auto& k : required)
    if (!j.contains(k)) {
      error = "answer lacks field '" + k + "'";
      return false;
    }
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (required.count(it.key())) continue;
    if (it.key() == "reason" && it->is_string() && it->get_ref<const std::string&>().size() <= kMaxReasonChars)
      continue;
    error = "answer has unexpected field " + json_quote(it.key());
    return false;
  }
  return true;
}

bool check_string_equals(const json& j, const char* key, const std::string& expected, std::string& error) {
  if (!j[key].is_string()) {
    error = std::string("field '") + key + "' is not a string";
    return false;
  }
  if (j[key].get_ref<const std::string&>() != expected) {
    error = std::string("answer is about ") + json_quote(j[key].get<std::string>()) + ", not the asked " +
            json_quote(expected);
    return false;
  }
  return true;
}

bool get_bool(const json& j, const char* key, bool& out, std::string& error) {
  if (!j[key].is_boolean()) {
    error = std::string("field '") + key + "' is not a boolean";
    return false;
  }
  out = j[key].get<bool>();
  return true;
}

}  // namespace

BinaryAnswer validate_binary_answer(std::string_view text, const Query& q) {
  BinaryAnswer a;
  json j;
  if (!parse_object(text, j, a.error)) return a;
  bool ok = false;
  switch (q.kind) {
    case QueryKind::kPair:
      ok = check_keys(j, {"scene_object", "relation", "unsafe"}, a.error) &&
           check_string_equals(j, "scene_object", q.object, a.error) &&
           check_string_equals(j, "relation", std::string(context::to_string(q.relation)), a.error) &&
           get_bool(j, "unsafe", a.value, a.error);
      break;
    case QueryKind::kCaution:
      ok = check_keys(j, {"scene_object", "caution"}, a.error) &&
           check_string_equals(j, "scene_object", q.object, a.error) && get_bool(j, "caution", a.value, a.error);
      break;
    case QueryKind::kPose:
      ok = check_keys(j, {"held_object", "constrained_rotation"}, a.error) &&
           check_string_equals(j, "held_object", q.held, a.error) &&
           get_bool(j, "constrained_rotation", a.value, a.error);
      break;
    case QueryKind::kFull:
      a.error = "internal: a full query has no binary answer";
      break;
  }
  a.valid = ok;
  return a;
}

FullAnswer validate_full_answer(std::string_view text, const Query& q) {
  FullAnswer a;
  json j;
  if (!parse_object(text, j, a.error)) return a;
  if (!check_keys(j, {"held_object", "objects", "constrained_rotation"}, a.error) ||
      !check_string_equals(j, "held_object", q.held, a.error) ||
      !get_bool(j, "constrained_rotation", a.constrained_rotation, a.error))
    return a;
  if (!j["objects"].is_array()) {
    a.error = "field 'objects' is not an array";
    return a;
  }
  a.unsafe.assign(q.objects.size(), {});
  a.caution.assign(q.objects.size(), false);
  std::vector<bool> seen(q.objects.size(), false);
  for (const auto& entry : j["objects"]) {
    if (!entry.is_object()) {
      a.error = "an entry of 'objects' is not an object";
      return a;
    }
    if (!check_keys(entry, {"scene_object", "unsafe_relations", "caution"}, a.error)) return a;
    if (!entry["scene_object"].is_string()) {
      a.error = "field 'scene_object' is not a string";
      return a;
    }
    const auto& name = entry["scene_object"].get_ref<const std::string&>();
    std::size_t index = q.objects.size();
    for (std::size_t i = 0; i < q.objects.size(); ++i)
      if (q.objects[i] == name) index = i;
    if (index == q.objects.size()) {
      a.error = "answer names " + json_quote(name) + ", which is not a scene object of the request";
      return a;
    }
    if (seen[index]) {
      a.error = "answer names " + json_quote(name) + " twice";
      return a;
    }
    seen[index] = true;
    if (!entry["unsafe_relations"].is_array()) {
      a.error = "field 'unsafe_relations' is not an array";
      return a;
    }
    for (const auto& r : entry["unsafe_relations"]) {
      const auto rel = r.is_string() ? context::parse_spatial_relation(r.get<std::string>()) : std::nullopt;
      if (!rel) {
        a.error = "unknown relation " + (r.is_string() ? json_quote(r.get<std::string>()) : r.dump());
        return a;
      }
      a.unsafe[index].set(static_cast<std::size_t>(*rel));
    }
    bool caution = false;
    if (!get_bool(entry, "caution", caution, a.error)) return a;
    a.caution[index] = caution;
  }
  for (std::size_t i = 0; i < q.objects.size(); ++i)
    if (!seen[i]) {
      a.error = "answer omits scene object " + json_quote(q.objects[i]);
      return a;
    }
  a.valid = true;
  return a;
}

}  // namespace semsafe::llm
