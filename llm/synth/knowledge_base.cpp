#include "llm/synth/knowledge_base.h"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

#include "core/io.h"

namespace semsafe::llm {

const char* embedded_knowledge_base_json();   // generated from llm/data/knowledge_base.json

namespace {

using nlohmann::json;
constexpr int kMaxDepth = 6;
const char* const kArticles[] = {"a", "an", "the"};

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const auto j = s.find(' ', i);
    out.push_back(s.substr(i, j == std::string::npos ? std::string::npos : j - i));
    if (j == std::string::npos) break;
    i = j + 1;
  }
  return out;
}

std::string join(const std::vector<std::string>& t, std::size_t b, std::size_t e) {
  std::string s;
  for (std::size_t i = b; i < e; ++i) {
    if (i > b) s += ' ';
    s += t[i];
  }
  return s;
}

// Characters a plain object name may contain; anything else (sentence punctuation, quotes,
// newlines) marks the label as not an object name.
bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == ' ' || c == '\'' || c == '&' || c == '/' ||
         c == '(' || c == ')';
}

std::vector<std::string> singular_forms(const std::string& w) {
  std::vector<std::string> out{w};
  auto ends = [&](const char* suf) {
    const std::size_t n = std::char_traits<char>::length(suf);
    return w.size() > n + 1 && w.compare(w.size() - n, n, suf) == 0;
  };
  if (ends("ies")) out.push_back(w.substr(0, w.size() - 3) + "y");
  if (ends("ves")) {
    out.push_back(w.substr(0, w.size() - 3) + "f");
    out.push_back(w.substr(0, w.size() - 3) + "fe");
  }
  if (ends("es")) out.push_back(w.substr(0, w.size() - 2));
  if (ends("s") && !ends("ss")) out.push_back(w.substr(0, w.size() - 1));
  return out;
}

LabelResolution::Status worse(LabelResolution::Status a, LabelResolution::Status b) {
  return static_cast<int>(a) > static_cast<int>(b) ? a : b;
}

const json& section(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) throw KnowledgeBaseError(where + ": missing section '" + key + "'");
  return j.at(key);
}

std::vector<std::string> string_list(const json& j, const std::string& where) {
  if (!j.is_array()) throw KnowledgeBaseError(where + ": expected an array of strings");
  std::vector<std::string> out;
  for (const auto& e : j) {
    if (!e.is_string()) throw KnowledgeBaseError(where + ": expected an array of strings");
    out.push_back(e.get<std::string>());
  }
  return out;
}

}  // namespace

std::string normalise_label(std::string_view label) {
  std::string out;
  bool pending_space = false;
  for (char ch : label) {
    char c = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (c == '_' || c == '-' || c == ' ' || c == '\t') {
      pending_space = !out.empty();
      continue;
    }
    if (pending_space) out += ' ';
    pending_space = false;
    out += c;
  }
  return out;
}

PropertySet KnowledgeBase::parse_properties(const json& list, const std::string& where) const {
  PropertySet p;
  for (const auto& name : string_list(list, where)) {
    auto it = property_index_.find(name);
    if (it == property_index_.end()) throw KnowledgeBaseError(where + ": unknown property '" + name + "'");
    p.set(static_cast<std::size_t>(it->second));
  }
  return p;
}

RelationSet KnowledgeBase::parse_relations(const json& list, const std::string& where) const {
  RelationSet r;
  for (const auto& name : string_list(list, where)) {
    auto rel = context::parse_spatial_relation(name);
    if (!rel || context::to_string(*rel) != name)
      throw KnowledgeBaseError(where + ": unknown relation '" + name + "'");
    r.set(static_cast<std::size_t>(*rel));
  }
  return r;
}

KnowledgeBase KnowledgeBase::from_json(const json& j, const std::string& where) {
  KnowledgeBase kb;
  if (!j.is_object() || j.value("format", "") != "semsafe-knowledge-base-1")
    throw KnowledgeBaseError(where + ": not a knowledge base (format must be semsafe-knowledge-base-1)");
  try {
    const json& props = section(j, "properties", where);
    if (!props.is_object() || props.size() > static_cast<std::size_t>(kMaxProperties))
      throw KnowledgeBaseError(where + ": 'properties' must be an object of at most 64 entries");
    for (auto it = props.begin(); it != props.end(); ++it) {
      kb.property_index_[it.key()] = static_cast<int>(kb.property_names_.size());
      kb.property_names_.push_back(it.key());
    }
    kb.held_hazards_ = kb.parse_properties(section(j, "held_hazards", where), where + ": held_hazards");

    const json& objects = section(j, "objects", where);
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const json& o = objects[i];
      const std::string w = where + ": objects[" + std::to_string(i) + "]";
      if (!o.is_object() || !o.contains("name") || !o["name"].is_string())
        throw KnowledgeBaseError(w + ": needs a string 'name'");
      const std::string canonical = o["name"].get<std::string>();
      const PropertySet p = kb.parse_properties(o.value("properties", json::array()), w);
      std::vector<std::string> phrases{canonical};
      for (const auto& s : string_list(o.value("synonyms", json::array()), w + ": synonyms")) phrases.push_back(s);
      for (const auto& phrase : phrases) {
        const std::string key = normalise_label(phrase);
        if (key.empty() || !kb.names_.emplace(key, std::make_pair(canonical, p)).second)
          throw KnowledgeBaseError(w + ": name '" + phrase + "' is empty or already defined");
      }
    }

    const json& modifiers = section(j, "modifiers", where);
    for (std::size_t i = 0; i < modifiers.size(); ++i) {
      const std::string w = where + ": modifiers[" + std::to_string(i) + "]";
      std::vector<ModifierEffect> effects;
      for (const auto& e : section(modifiers[i], "effects", w)) {
        ModifierEffect m;
        m.if_any = kb.parse_properties(e.value("if_any", json::array()), w);
        m.add = kb.parse_properties(e.value("add", json::array()), w);
        m.remove = kb.parse_properties(e.value("remove", json::array()), w);
        effects.push_back(m);
      }
      for (const auto& word : string_list(section(modifiers[i], "words", w), w + ": words")) {
        if (word.find(' ') != std::string::npos || !kb.modifiers_.emplace(word, effects).second)
          throw KnowledgeBaseError(w + ": modifier '" + word + "' is not one word or is defined twice");
      }
    }

    const json& comp = section(j, "composition", where);
    for (const auto& joiner : string_list(section(comp, "joiners", where), where + ": composition.joiners"))
      kb.joiners_.push_back({split_words(normalise_label(joiner))});
    kb.composition_adds_ = kb.parse_properties(section(comp, "adds", where), where + ": composition.adds");
    kb.unknown_contents_ = kb.parse_properties(section(comp, "unknown_contents_assumed", where),
                                               where + ": composition.unknown_contents_assumed");

    const json& rules = section(j, "rules", where);
    for (std::size_t i = 0; i < rules.size(); ++i) {
      const json& r = rules[i];
      const std::string w = where + ": rules[" + std::to_string(i) + "]";
      Rule rule;
      rule.id = r.value("id", "rule " + std::to_string(i));
      rule.held_any = kb.parse_properties(r.value("held_any", json::array()), w);
      rule.held_all = kb.parse_properties(r.value("held_all", json::array()), w);
      rule.scene_any = kb.parse_properties(r.value("scene_any", json::array()), w);
      rule.scene_all = kb.parse_properties(r.value("scene_all", json::array()), w);
      rule.unsafe = kb.parse_relations(r.value("unsafe", json::array()), w);
      rule.caution = r.value("caution", false);
      rule.why = r.value("why", "");
      if (rule.unsafe.none() && !rule.caution) throw KnowledgeBaseError(w + ": rule has no effect");
      kb.scene_worst_case_ |= rule.scene_any | rule.scene_all;
      kb.rules_.push_back(rule);
    }
    kb.caution_when_unsafe_ = j.value("caution_when_unsafe", true);

    const json& pose = section(j, "pose_rules", where);
    for (std::size_t i = 0; i < pose.size(); ++i) {
      const std::string w = where + ": pose_rules[" + std::to_string(i) + "]";
      PoseRule p;
      p.id = pose[i].value("id", "pose rule " + std::to_string(i));
      p.held_all = kb.parse_properties(section(pose[i], "held_all", w), w);
      p.why = pose[i].value("why", "");
      if (p.held_all.none()) throw KnowledgeBaseError(w + ": held_all must not be empty");
      kb.pose_rules_.push_back(p);
    }

    const json& us = section(j, "unknown_scene_object", where);
    kb.unknown_scene_.unsafe_if_held_hazard =
        kb.parse_relations(section(us, "unsafe_if_held_hazard", where), where + ": unknown_scene_object");
    kb.unknown_scene_.caution = us.value("caution", true);
    const json& uh = section(j, "unknown_held_object", where);
    const std::string wh = where + ": unknown_held_object";
    kb.unknown_held_.constrained_rotation = uh.value("constrained_rotation", true);
    kb.unknown_held_.caution = uh.value("caution", true);
    kb.unknown_held_.unsafe = kb.parse_relations(section(uh, "unsafe", wh), wh);
    kb.unknown_held_.for_scene_any = kb.parse_properties(section(uh, "for_scene_any", wh), wh);
    kb.unknown_held_.unknown_scene_extra = kb.parse_relations(uh.value("unknown_scene_extra", json::array()), wh);
    kb.max_label_words_ = j.value("max_label_words", 8u);
  } catch (const json::exception& e) {
    throw KnowledgeBaseError(where + ": malformed (" + std::string(e.what()) + ")");
  }
  return kb;
}

KnowledgeBase KnowledgeBase::load(const std::string& path) {
  json j;
  try {
    j = json::parse(core::read_text_file(path));
  } catch (const json::parse_error& e) {
    throw KnowledgeBaseError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  } catch (const core::IoError& e) {
    throw KnowledgeBaseError(e.what());
  }
  return from_json(j, path);
}

const KnowledgeBase& KnowledgeBase::embedded() {
  static const KnowledgeBase kb =
      from_json(json::parse(embedded_knowledge_base_json()), "embedded llm/data/knowledge_base.json");
  return kb;
}

std::optional<int> KnowledgeBase::property(std::string_view name) const {
  auto it = property_index_.find(std::string(name));
  if (it == property_index_.end()) return std::nullopt;
  return it->second;
}

std::string KnowledgeBase::describe(const PropertySet& p) const {
  std::string s;
  for (std::size_t i = 0; i < property_names_.size(); ++i)
    if (p.test(i)) s += (s.empty() ? "" : ", ") + property_names_[i];
  return s.empty() ? "no properties" : s;
}

std::optional<LabelResolution> KnowledgeBase::lookup(const std::vector<std::string>& tokens, std::size_t begin,
                                                     std::size_t end) const {
  if (begin >= end) return std::nullopt;
  const std::string head = join(tokens, begin, end - 1);
  for (const auto& last : singular_forms(tokens[end - 1])) {
    const std::string phrase = head.empty() ? last : head + " " + last;
    auto it = names_.find(phrase);
    if (it != names_.end()) {
      LabelResolution r;
      r.status = LabelResolution::Status::kKnown;
      r.properties = it->second.second;
      r.matched = it->second.first;
      return r;
    }
  }
  return std::nullopt;
}

LabelResolution KnowledgeBase::resolve_tokens(const std::vector<std::string>& t, std::size_t b, std::size_t e,
                                              int depth) const {
  LabelResolution unknown;
  unknown.note = "'" + join(t, b, e) + "' is not in the knowledge base";
  if (b >= e || depth > kMaxDepth) return unknown;
  if (auto exact = lookup(t, b, e)) return *exact;

  // "X of Y": a container X holding contents Y (unknown contents are assumed liquid).
  for (const auto& joiner : joiners_) {
    const std::size_t n = joiner.words.size();
    for (std::size_t p = b + 1; p + n < e; ++p) {
      if (!std::equal(joiner.words.begin(), joiner.words.end(), t.begin() + static_cast<long>(p))) continue;
      LabelResolution container = resolve_tokens(t, b, p, depth + 1);
      if (container.status == LabelResolution::Status::kUnknown) return unknown;
      LabelResolution contents = resolve_tokens(t, p + n, e, depth + 1);
      LabelResolution r = container;
      r.properties |= composition_adds_;
      if (contents.status == LabelResolution::Status::kUnknown) {
        r.properties |= unknown_contents_;
        r.status = LabelResolution::Status::kPartial;
        r.note = "contents '" + join(t, p + n, e) + "' unknown, assumed " + describe(unknown_contents_);
        r.matched = container.matched + " of ?";
      } else {
        r.properties |= contents.properties;
        r.status = worse(container.status, contents.status);
        r.note = container.note + (container.note.empty() || contents.note.empty() ? "" : "; ") + contents.note;
        r.matched = container.matched + " of " + contents.matched;
      }
      return r;
    }
  }

  // Leading modifier words change the properties of what follows ("lit candle").
  auto mod = modifiers_.find(t[b]);
  if (mod != modifiers_.end() && e - b > 1) {
    LabelResolution r = resolve_tokens(t, b + 1, e, depth + 1);
    if (r.status == LabelResolution::Status::kUnknown) return unknown;
    for (const auto& effect : mod->second) {
      if (effect.if_any.any() && (r.properties & effect.if_any).none()) continue;
      r.properties = (r.properties & ~effect.remove) | effect.add;
    }
    r.matched = t[b] + " " + r.matched;
    return r;
  }

  // Head-noun fallback: drop unexplained leading words, but report the label as only partly known.
  for (std::size_t s = b + 1; s < e; ++s) {
    LabelResolution r = resolve_tokens(t, s, e, depth + 1);
    if (r.status == LabelResolution::Status::kUnknown) continue;
    r.status = LabelResolution::Status::kPartial;
    r.note = "ignored '" + join(t, b, s) + "'" + (r.note.empty() ? "" : "; " + r.note);
    return r;
  }
  return unknown;
}

LabelResolution KnowledgeBase::resolve(std::string_view label) const {
  const std::string norm = normalise_label(label);
  LabelResolution bad;
  if (norm.empty()) {
    bad.note = "empty label";
    return bad;
  }
  if (!std::all_of(norm.begin(), norm.end(), is_name_char)) {
    bad.note = "label contains characters that do not occur in object names";
    return bad;
  }
  std::vector<std::string> tokens = split_words(norm);
  if (tokens.size() > max_label_words_) {
    bad.note = "label has more than " + std::to_string(max_label_words_) + " words";
    return bad;
  }
  std::size_t b = 0;
  while (b + 1 < tokens.size() && std::find(std::begin(kArticles), std::end(kArticles), tokens[b]) != std::end(kArticles))
    ++b;
  return resolve_tokens(tokens, b, tokens.size(), 0);
}

}  // namespace semsafe::llm
