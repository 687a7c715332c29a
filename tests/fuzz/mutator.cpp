#include "fuzz/mutator.h"

#include <algorithm>
#include <sstream>
#include <vector>

namespace semsafe::fuzz {
namespace {

using nlohmann::json;

// Stands in the tree for text JSON cannot hold (1e999, NaN, a 10 000-deep nesting) and is
// replaced in the dumped text.
const std::string kPlaceholder = "\x01" "fuzz" "\x01";
const std::string kPlaceholderDumped = "\"\\u0001fuzz\\u0001\"";

// Every node's pointer, breadth first (the inputs are small and shallow).
std::vector<json::json_pointer> pointers(const json& root) {
  std::vector<json::json_pointer> out = {json::json_pointer()};
  for (std::size_t i = 0; i < out.size(); ++i) {
    const json& node = root.at(out[i]);
    if (node.is_object()) {
      for (const auto& item : node.items()) out.push_back(out[i] / item.key());
    } else if (node.is_array()) {
      for (std::size_t k = 0; k < node.size(); ++k) out.push_back(out[i] / k);
    }
  }
  return out;
}

std::string replace_placeholder(const std::string& dumped, const std::string& with) {
  const auto at = dumped.find(kPlaceholderDumped);
  if (at == std::string::npos) return dumped;
  return dumped.substr(0, at) + with + dumped.substr(at + kPlaceholderDumped.size());
}

}  // namespace

std::string Mutator::extreme_number() {
  static const char* const kNumbers[] = {"1e999", "-1e999", "NaN", "Infinity", "-Infinity", "1e308", "-1e308",
                                         "1e-320", "-0.0", "0", "-1", "-1e9", "1e9", "50", "0.5", "3.7",
                                         "2147483648", "4294967296", "9223372036854775808",
                                         "-9223372036854775809", "18446744073709551616", "1e20", "00", "1.", ".5"};
  return kNumbers[below(std::size(kNumbers))];
}

std::string Mutator::nasty_string() {
  switch (below(5)) {
    case 0: return std::string(below(20000) + 1, 'x');
    case 1: return "line one\nline two\r\n\tand a tab";
    case 2: return std::string("nul\0inside", 10);
    case 3: return "../../../../etc/passwd";
    default: return "";
  }
}

std::string Mutator::mutate_json(json j) {
  const auto all = pointers(j);
  const json::json_pointer at = all[below(all.size())];
  json& node = j.at(at);
  const std::string where = at.to_string();
  std::string token;   // text for the placeholder, if one is used
  switch (below(11)) {
    case 0:   // delete the node from its parent
      if (!at.empty()) {
        json& parent = j.at(at.parent_pointer());
        if (parent.is_object()) parent.erase(at.back());
        else parent.erase(static_cast<std::size_t>(std::stoul(at.back())));
      }
      last_ = "json: delete " + where;
      break;
    case 1:   // duplicate: an object member under a near name, an array element twice
      if (node.is_object() && !node.empty()) {
        // The same key twice, as text (a tree cannot hold it), the copy with another value.
        const std::size_t twice = below(node.size());
        token = "{";
        std::size_t k = 0;
        for (const auto& item : node.items()) {
          const std::string member = json(item.key()).dump() + ":";
          token += (k ? "," : "") + member + item.value().dump();
          if (k++ == twice) token += "," + member + (below(2) ? item.value().dump() : std::string("null"));
        }
        token += "}";
        node = kPlaceholder;
        last_ = "json: a key twice in " + where;
      } else if (node.is_array() && !node.empty()) {
        node.push_back(node[below(node.size())]);
        last_ = "json: duplicate an element of " + where;
      } else {
        last_ = "json: nothing to duplicate at " + where;
      }
      break;
    case 2: {   // swap the value's type
      const json options[] = {nullptr, true, false, "text", 0, -1, 1.5, json::array(), json::object(), json::array({node}),
                              json{{"value", node}}};
      node = options[below(std::size(options))];
      last_ = "json: swap type at " + where + " to " + node.dump().substr(0, 40);
      break;
    }
    case 3:
      token = extreme_number();
      node = kPlaceholder;
      last_ = "json: number " + token + " at " + where;
      break;
    case 4:
      if (below(5) == 0) {   // invalid UTF-8 cannot be dumped from the tree: it goes in as text
        token = "\"\xff\xfe invalid utf-8 \xc3\"";
        node = kPlaceholder;
      } else {
        node = nasty_string();
      }
      last_ = "json: nasty string at " + where;
      break;
    case 5: {   // deep nesting, written as text (the tree itself is never deep)
      const std::size_t depth = below(20000) + 1;
      const bool arrays = below(2) == 0;
      token.reserve(depth * 8);
      for (std::size_t i = 0; i < depth; ++i) token += arrays ? "[" : "{\"a\":";
      token += "1";
      for (std::size_t i = 0; i < depth; ++i) token += arrays ? "]" : "}";
      node = kPlaceholder;
      last_ = "json: nesting " + std::to_string(depth) + " deep at " + where;
      break;
    }
    case 6:   // rename a member (a typo): the reader must say which key it does not know
      if (node.is_object() && !node.empty()) {
        auto it = node.begin();
        std::advance(it, static_cast<long>(below(node.size())));
        std::string key = it.key();
        const json value = it.value();
        node.erase(it);
        if (key.empty()) key = "k";
        key[below(key.size())] = static_cast<char>('a' + below(26));
        node[key] = value;
        last_ = "json: rename a member of " + where + " to " + key;
      } else {
        last_ = "json: nothing to rename at " + where;
      }
      break;
    case 7:
      if (node.is_object()) node[below(2) ? "unexpected" : nasty_string()] = 1;
      last_ = "json: add a member to " + where;
      break;
    case 8: {   // a huge array (caps on counts)
      const json element = node.is_array() && !node.empty() ? node[0] : node;
      const std::size_t n = below(3000) + 2;
      node = json::array();
      for (std::size_t i = 0; i < n; ++i) node.push_back(element);
      last_ = "json: " + std::to_string(n) + " copies at " + where;
      break;
    }
    case 9: {   // a number nudged: negative, zero, scaled by a huge factor
      if (node.is_number()) {
        const double v = node.get<double>();
        const double options[] = {-v, 0.0, v * 1e6, v * 1e-6, v + 0.5, -1e-9};
        node = options[below(std::size(options))];
      }
      last_ = "json: nudge the number at " + where;
      break;
    }
    default:
      node = below(2) ? json::array() : json::object();
      last_ = "json: empty container at " + where;
      break;
  }
  try {
    return replace_placeholder(j.dump(), token);
  } catch (const json::type_error&) {   // a renamed key broke UTF-8: the tree cannot be written
    last_ += " (not dumpable; unchanged)";
    return j.dump(-1, ' ', false, json::error_handler_t::replace);
  }
}

std::string Mutator::mutate_json_text(const std::string& text) {
  if (below(4) == 0) return mutate_bytes(text);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception&) {
    return mutate_bytes(text);
  }
  return mutate_json(std::move(j));
}

std::string Mutator::mutate_bytes(const std::string& text) {
  std::string s = text;
  const std::size_t n = s.size();
  const std::size_t a = below(n + 1), b = std::min(n, a + below(64) + 1);
  switch (below(7)) {
    case 0:
      if (n) s[below(n)] ^= static_cast<char>(1u << below(8));
      last_ = "bytes: flip a bit";
      break;
    case 1: {
      static const char kSpecial[] = "{}[]\",:\\\0\n-.e0";
      if (n) s[below(n)] = kSpecial[below(sizeof kSpecial - 1)];
      last_ = "bytes: set a structural byte";
      break;
    }
    case 2:
      s.resize(below(n + 1));
      last_ = "bytes: truncate to " + std::to_string(s.size());
      break;
    case 3:
      s.erase(a, b - a);
      last_ = "bytes: delete a range";
      break;
    case 4:
      s.insert(a, text.substr(a, b - a));
      last_ = "bytes: duplicate a range";
      break;
    case 5: {
      std::string junk;
      for (std::size_t i = below(16) + 1; i > 0; --i) junk += static_cast<char>(below(256));
      s.insert(a, junk);
      last_ = "bytes: insert random bytes";
      break;
    }
    default:
      s.insert(a, std::string(below(20000) + 1, below(2) ? '9' : '['));
      last_ = "bytes: insert a long run";
      break;
  }
  return s;
}

std::string Mutator::mutate_lines(const std::string& text) {
  if (below(4) == 0) return mutate_bytes(text);
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  if (lines.empty()) lines.push_back("");
  const std::size_t i = below(lines.size());
  switch (below(5)) {
    case 0:
      lines.erase(lines.begin() + static_cast<long>(i));
      last_ = "lines: delete line " + std::to_string(i + 1);
      break;
    case 1:
      lines.insert(lines.begin() + static_cast<long>(i), lines[i]);
      last_ = "lines: duplicate line " + std::to_string(i + 1);
      break;
    case 2:
      std::swap(lines[i], lines[below(lines.size())]);
      last_ = "lines: swap two lines";
      break;
    case 3: {   // replace one token with an extreme one
      std::istringstream ls(lines[i]);
      std::vector<std::string> tokens;
      for (std::string t; ls >> t;) tokens.push_back(t);
      const std::string extremes[] = {extreme_number(), "nan", "inf", "-nan", "", "../x.png", "/etc/passwd",
                                      std::string(5000, '7'), "0x10", "#"};
      const std::string with = extremes[below(std::size(extremes))];
      if (tokens.empty()) tokens.push_back(with);
      else tokens[below(tokens.size())] = with;
      std::string joined;
      for (const auto& t : tokens) joined += (joined.empty() ? "" : " ") + t;
      lines[i] = joined;
      last_ = "lines: token '" + with.substr(0, 20) + "' in line " + std::to_string(i + 1);
      break;
    }
    default:
      lines[i] += " extra";
      last_ = "lines: extra column in line " + std::to_string(i + 1);
      break;
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

}  // namespace semsafe::fuzz
