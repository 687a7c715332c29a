#include "llm/synth/answer_schema.h"

#include <cctype>
#include <set>

namespace semsafe::llm {
namespace {

using nlohmann::json;

constexpr std::size_t kMaxReasonChars = 1000;
constexpr std::size_t kMaxQuotedChars = 60;   // of answer text quoted in an error
constexpr std::size_t kMaxParserMessageChars = 160;
// Each unclosed prose brace costs a scan to the end of the text; bounding their number keeps
// the reader linear in the text's length on any input.
constexpr int kMaxStrayBraces = 32;

constexpr std::size_t npos = std::string_view::npos;

// One past the '}' that closes the '{' at `open`, counting braces outside JSON strings only;
// npos when the text ends first.
std::size_t balanced_end(std::string_view t, std::size_t open) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = open; i < t.size(); ++i) {
    const char c = t[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{') {
      ++depth;
    } else if (c == '}' && --depth == 0) {
      return i + 1;
    }
  }
  return npos;
}

// A JSON object's '{' is followed by a key or by its '}'; prose braces ("{sic}", ":-{") are not.
bool opens_json_object(std::string_view t, std::size_t open) {
  const auto next = t.find_first_not_of(" \t\r\n", open + 1);
  return next != npos && (t[next] == '"' || t[next] == '}');
}

std::string quoted_excerpt(std::string_view t) {
  std::string s(t.substr(0, kMaxQuotedChars));
  return json_quote(s) + (t.size() > kMaxQuotedChars ? "..." : "");
}

// nlohmann's message without its "[json.exception.parse_error.101] " prefix, shortened.
std::string parser_message(const json::exception& e) {
  std::string m = e.what();
  if (const auto b = m.find("] "); b != std::string::npos) m = m.substr(b + 2);
  if (m.size() > kMaxParserMessageChars) m = m.substr(0, kMaxParserMessageChars) + "...";
  return m;
}

std::string type_name_of(const json& j) {
  if (j.is_object()) return "a JSON object";
  if (j.is_array()) return "a JSON array";
  if (j.is_string()) return "a JSON string";
  if (j.is_number()) return "a JSON number";
  if (j.is_boolean()) return "a JSON boolean";
  return "JSON null";
}

std::string_view trimmed(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

// --- schema checks; `where` is "" for the top level or "objects[i]." for an entry ---

bool check_keys(const json& j, const std::set<std::string>& required, const std::string& where, std::string& error) {
  for (const auto& k : required)
    if (!j.contains(k)) {
      error = "answer lacks field '" + where + k + "'";
      return false;
    }
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (required.count(it.key())) continue;
    if (it.key() == "reason" && it->is_string()) {
      if (it->get_ref<const std::string&>().size() <= kMaxReasonChars) continue;
      error = "field '" + where + "reason' is longer than " + std::to_string(kMaxReasonChars) + " characters";
      return false;
    }
    error = "answer has unexpected field " + json_quote(where + it.key());
    return false;
  }
  return true;
}

bool get_string(const json& j, const char* key, const std::string& where, std::string& out, std::string& error) {
  if (!j[key].is_string()) {
    error = "field '" + where + key + "' is " + type_name_of(j[key]) + ", not a string";
    return false;
  }
  out = j[key].get<std::string>();
  return true;
}

bool check_names(const json& j, const char* key, const std::string& expected, std::string& error) {
  std::string got;
  if (!get_string(j, key, "", got, error)) return false;
  if (got != expected) {
    error = "answer is about " + json_quote(got) + ", not the asked " + json_quote(expected);
    return false;
  }
  return true;
}

bool get_bool(const json& j, const char* key, const std::string& where, bool& out, std::string& error) {
  if (!j[key].is_boolean()) {
    error = "field '" + where + key + "' is " + type_name_of(j[key]) +
            ", not a boolean";
    return false;
  }
  out = j[key].get<bool>();
  return true;
}

bool read_relation(const json& r, const std::string& where, context::SpatialRelation& out, std::string& error) {
  if (!r.is_string()) {
    error = "field '" + where + "' is " + type_name_of(r) +
            ", not a relation name";
    return false;
  }
  const auto rel = context::parse_spatial_relation(r.get_ref<const std::string&>());
  if (!rel) {
    error = "field '" + where + "' is " + json_quote(r.get<std::string>()) + ", not a relation name";
    return false;
  }
  out = *rel;
  return true;
}

bool read_binary(const json& j, const Query& q, Answer& a) {
  switch (q.kind) {
    case QueryKind::kPair: {
      context::SpatialRelation rel{};
      if (!check_keys(j, {"scene_object", "relation", "unsafe"}, "", a.error) ||
          !check_names(j, "scene_object", q.object, a.error) || !read_relation(j["relation"], "relation", rel, a.error))
        return false;
      if (rel != q.relation) {
        a.error = "answer is about relation " + std::string(context::to_string(rel)) + ", not the asked " +
                  std::string(context::to_string(q.relation));
        return false;
      }
      return get_bool(j, "unsafe", "", a.value, a.error);
    }
    case QueryKind::kCaution:
      return check_keys(j, {"scene_object", "caution"}, "", a.error) &&
             check_names(j, "scene_object", q.object, a.error) && get_bool(j, "caution", "", a.value, a.error);
    case QueryKind::kPose:
      if (!check_keys(j, {"held_object", "constrained_rotation"}, "", a.error) ||
          !check_names(j, "held_object", q.held, a.error) ||
          !get_bool(j, "constrained_rotation", "", a.value, a.error))
        return false;
      a.constrained_rotation = a.value;
      return true;
    case QueryKind::kFull:
      break;
  }
  return false;
}

bool read_full_entry(const json& entry, std::size_t n, const Query& q, std::vector<bool>& seen, Answer& a) {
  const std::string where = "objects[" + std::to_string(n) + "].";
  if (!entry.is_object()) {
    a.error = "entry '" + where.substr(0, where.size() - 1) + "' is " + type_name_of(entry) + ", not an object";
    return false;
  }
  std::string name;
  if (!check_keys(entry, {"scene_object", "unsafe_relations", "caution"}, where, a.error) ||
      !get_string(entry, "scene_object", where, name, a.error))
    return false;
  std::size_t index = q.objects.size();
  for (std::size_t i = 0; i < q.objects.size(); ++i)
    if (q.objects[i] == name) index = i;
  if (index == q.objects.size()) {
    a.error = "answer names " + json_quote(name) + ", which is not a scene object of the request";
    return false;
  }
  if (seen[index]) {
    a.error = "answer names " + json_quote(name) + " twice";
    return false;
  }
  seen[index] = true;
  const json& relations = entry["unsafe_relations"];
  if (!relations.is_array()) {
    a.error = "field '" + where + "unsafe_relations' is " +
              type_name_of(relations) + ", not an array";
    return false;
  }
  for (std::size_t r = 0; r < relations.size(); ++r) {
    context::SpatialRelation rel{};
    if (!read_relation(relations[r], where + "unsafe_relations[" + std::to_string(r) + "]", rel, a.error)) return false;
    a.unsafe[index].set(static_cast<std::size_t>(rel));
  }
  bool caution = false;
  if (!get_bool(entry, "caution", where, caution, a.error)) return false;
  a.caution[index] = caution;
  return true;
}

bool read_full(const json& j, const Query& q, Answer& a) {
  if (!check_keys(j, {"held_object", "objects", "constrained_rotation"}, "", a.error) ||
      !check_names(j, "held_object", q.held, a.error) ||
      !get_bool(j, "constrained_rotation", "", a.constrained_rotation, a.error))
    return false;
  const json& objects = j["objects"];
  if (!objects.is_array()) {
    a.error = "field 'objects' is " + type_name_of(objects) + ", not an array";
    return false;
  }
  a.unsafe.assign(q.objects.size(), {});
  a.caution.assign(q.objects.size(), false);
  std::vector<bool> seen(q.objects.size(), false);
  for (std::size_t n = 0; n < objects.size(); ++n)
    if (!read_full_entry(objects[n], n, q, seen, a)) return false;
  for (std::size_t i = 0; i < q.objects.size(); ++i)
    if (!seen[i]) {
      a.error = "answer omits scene object " + json_quote(q.objects[i]);
      return false;
    }
  return true;
}

}  // namespace

LocatedObject locate_answer_object(std::string_view text) {
  LocatedObject out;
  std::vector<std::size_t> offsets;
  json first;
  std::string first_invalid;
  std::size_t cut_at = npos;
  int stray_braces = 0;
  for (std::size_t i = text.find('{'); i != npos; i = text.find('{', i)) {
    const std::size_t end = balanced_end(text, i);
    if (end == npos) {
      if (opens_json_object(text, i)) {
        cut_at = i;
        break;
      }
      if (++stray_braces > kMaxStrayBraces) {
        out.error = "answer has more than " + std::to_string(kMaxStrayBraces) + " unclosed braces";
        return out;
      }
      ++i;   // a stray brace of the prose
      continue;
    }
    const std::string_view span = text.substr(i, end - i);
    json j = json::parse(span, nullptr, false);   // no exception per prose span: a hostile text has many
    if (!j.is_discarded()) {
      if (offsets.empty()) first = std::move(j);
      offsets.push_back(i);
    } else if (first_invalid.empty()) {
      try {
        const json again = json::parse(span);   // again, for the parser's message (it throws)
        (void)again;
      } catch (const json::exception& e) {   // parse_error, or out_of_range for a number overflow
        first_invalid = "the braced text at offset " + std::to_string(i) + " is not valid JSON (" + parser_message(e) + ")";
      }
    }
    i = end;
  }
  if (offsets.size() == 1 && cut_at == npos) {
    out.found = true;
    out.object = std::move(first);
    out.offset = offsets[0];
    return out;
  }
  if (!offsets.empty()) {
    std::string where;
    for (std::size_t n = 0; n < offsets.size(); ++n) where += (n ? ", " : "") + std::to_string(offsets[n]);
    if (cut_at != npos) where += ", " + std::to_string(cut_at) + " (cut off)";
    const std::size_t count = offsets.size() + (cut_at != npos);
    out.error = "answer holds " + std::to_string(count) + " JSON objects (at offsets " + where +
                "); expected exactly one";
    return out;
  }
  if (cut_at != npos) {
    out.cut_off = true;
    out.error = "answer is cut off: the JSON object that opens at offset " + std::to_string(cut_at) +
                " is not closed (" + std::to_string(text.size()) + " characters in all)";
    return out;
  }
  if (!first_invalid.empty()) {
    out.error = "answer holds no valid JSON object: " + first_invalid;
    return out;
  }
  const std::string_view t = trimmed(text);
  if (t.empty()) {
    out.error = "empty answer";
    return out;
  }
  const json whole = json::parse(t, nullptr, false);
  if (!whole.is_discarded()) {
    out.error = "answer is " + type_name_of(whole) + ", not a JSON object";
    return out;
  }
  out.error = "answer holds no JSON object: " + quoted_excerpt(t);
  return out;
}

Answer read_answer(std::string_view text, const Query& q) {
  Answer a;
  LocatedObject located = locate_answer_object(text);
  if (!located.found) {
    a.cut_off = located.cut_off;
    a.error = std::move(located.error);
    return a;
  }
  a.valid = q.kind == QueryKind::kFull ? read_full(located.object, q, a) : read_binary(located.object, q, a);
  return a;
}

BinaryAnswer validate_binary_answer(std::string_view text, const Query& q) {
  if (q.kind == QueryKind::kFull) {
    Answer a;
    a.error = "internal: a full query has no binary answer";
    return a;
  }
  return read_answer(text, q);
}

FullAnswer validate_full_answer(std::string_view text, const Query& q) {
  if (q.kind != QueryKind::kFull) {
    Answer a;
    a.error = "internal: only a full query has a full answer";
    return a;
  }
  return read_answer(text, q);
}

}  // namespace semsafe::llm
