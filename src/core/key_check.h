// One-line error messages about configuration keys and user text: unknown keys with a
// "did you mean" suggestion (the closest known key by edit distance), and quoting that keeps a
// message on one line whatever a file holds (control characters escaped, long text shortened).
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace semsafe::core {

// Levenshtein distance (insertions, deletions and substitutions of single bytes).
std::size_t edit_distance(std::string_view a, std::string_view b);

// The known key closest to key, if it is close enough to be a typo of it (a few edits, or the
// known key cut short or run on); nullopt otherwise.
std::optional<std::string> closest_key(std::string_view key, const std::vector<std::string_view>& known);

// " (did you mean 'steps'?)" for key "stepz", or "" when no known key is close.
std::string did_you_mean(std::string_view key, const std::vector<std::string_view>& known);

// "unknown key 'stepz' (did you mean 'steps'?)", or "unknown key 'zz' (known: a, b, c)".
std::string unknown_key_message(std::string_view key, const std::vector<std::string_view>& known);

// The message for the first key of object j that is not in known; nullopt when all are known
// (or j is not an object: its type is the caller's to check).
std::optional<std::string> unknown_key_in(const nlohmann::json& j, const std::vector<std::string_view>& known);

// nlohmann::json::parse, except that a key written twice in one object is an error (the parser
// would silently keep the last value): throws DuplicateKeyError("key 'steps' appears twice in one
// object"), and nlohmann's exceptions for text that is not JSON.
struct DuplicateKeyError : std::runtime_error { using std::runtime_error::runtime_error; };
nlohmann::json parse_json_strict(const std::string& text);

// How deeply j nests (a scalar is 1), counted without recursion. nlohmann::json parses any depth,
// but copying or writing a value recurses: a 200 000-deep array overflows the stack there.
std::size_t json_depth(const nlohmann::json& j);
// Deeper than any of the project's files (they nest at most 6 levels): readers refuse more.
inline constexpr std::size_t kMaxJsonDepth = 64;

// text on one line for a message: control characters as \n, \t, \xHH; more than max_chars
// shortened with "...".
std::string one_line(std::string_view text, std::size_t max_chars = 120);

}  // namespace semsafe::core
