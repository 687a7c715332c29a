#include "core/key_check.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <utility>

namespace semsafe::core {
namespace {

// A typo: a few edits (at most a third of the longer key, two for short keys, never half of it),
// or a known key cut short or run on ("mass" for "mass_kg", "steps_n" for "steps").
bool close(std::string_view key, std::string_view known, std::size_t d) {
  const std::size_t longer = std::max(key.size(), known.size());
  const std::string_view a = key.size() < known.size() ? key : known;
  const std::string_view b = key.size() < known.size() ? known : key;
  const bool cut = a.size() >= 2 && b.substr(0, a.size()) == a;
  return cut || (d <= std::max<std::size_t>(2, longer / 3) && 2 * d <= longer);
}

}  // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<std::string> closest_key(std::string_view key, const std::vector<std::string_view>& known) {
  // Keys are short; a very long one is no typo, and the quadratic distance need not be paid.
  if (key.size() > 256) return std::nullopt;
  std::optional<std::string> best;
  std::size_t best_distance = 0;
  for (const auto k : known) {
    const std::size_t d = edit_distance(key, k);
    if (close(key, k, d) && (!best || d < best_distance)) {
      best = std::string(k);
      best_distance = d;
    }
  }
  return best;
}

std::string did_you_mean(std::string_view key, const std::vector<std::string_view>& known) {
  const auto guess = closest_key(key, known);
  return guess ? " (did you mean '" + *guess + "'?)" : "";
}

std::string unknown_key_message(std::string_view key, const std::vector<std::string_view>& known) {
  std::string m = "unknown key '" + one_line(key, 60) + "'";
  if (const auto guess = closest_key(key, known)) return m + " (did you mean '" + *guess + "'?)";
  std::string list;
  for (const auto k : known) list += (list.empty() ? "" : ", ") + std::string(k);
  return m + " (known: " + list + ")";
}

std::optional<std::string> unknown_key_in(const nlohmann::json& j, const std::vector<std::string_view>& known) {
  if (!j.is_object()) return std::nullopt;
  for (const auto& item : j.items())
    if (std::find(known.begin(), known.end(), std::string_view(item.key())) == known.end())
      return unknown_key_message(item.key(), known);
  return std::nullopt;
}

nlohmann::json parse_json_strict(const std::string& text) {
  std::vector<std::set<std::string>> open_objects;   // the keys seen so far, innermost last
  const nlohmann::json::parser_callback_t check = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) open_objects.emplace_back();
    else if (event == Event::object_end && !open_objects.empty()) open_objects.pop_back();
    else if (event == Event::key && !open_objects.empty() && !open_objects.back().insert(parsed.get<std::string>()).second)
      throw DuplicateKeyError("key '" + one_line(parsed.get<std::string>(), 60) + "' appears twice in one object");
    return true;
  };
  return nlohmann::json::parse(text, check);
}

std::size_t json_depth(const nlohmann::json& j) {
  std::size_t deepest = 0;
  std::vector<std::pair<const nlohmann::json*, std::size_t>> todo = {{&j, 1}};
  while (!todo.empty()) {
    const auto [node, depth] = todo.back();
    todo.pop_back();
    deepest = std::max(deepest, depth);
    if (node->is_structured())
      for (const auto& child : *node) todo.emplace_back(&child, depth + 1);
  }
  return deepest;
}

std::string one_line(std::string_view text, std::size_t max_chars) {
  std::string out;
  for (const char c : text) {
    if (out.size() >= max_chars) return out + "...";
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (u < 0x20 || u == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace semsafe::core
