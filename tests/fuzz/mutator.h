// A small deterministic mutation engine for loader fuzzing: from one seed (std::mt19937_64, no
// global RNG) it turns a valid input into a broken one, by bytes (flips, truncation, deleted or
// duplicated ranges), by lines (for poses.txt-like files) or by JSON structure (deleted, renamed
// or duplicated keys, swapped value types, huge/NaN/negative numbers, deep nesting, very long
// strings, huge arrays). Each call says what it did, for the failure message.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <random>
#include <string>

namespace semsafe::fuzz {

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  // A JSON-structure mutation of valid JSON text most of the time, else a byte mutation.
  std::string mutate_json_text(const std::string& text);
  // Whitespace-separated tokens and lines (poses.txt, associations.txt), or bytes.
  std::string mutate_lines(const std::string& text);
  std::string mutate_bytes(const std::string& text);

  // What the last mutation did ("json: swap type at /objects/1/pos"), for failure messages.
  const std::string& last() const { return last_; }
  std::mt19937_64& rng() { return rng_; }

 private:
  std::size_t below(std::size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
  std::string mutate_json(nlohmann::json j);
  std::string extreme_number();
  std::string nasty_string();

  std::mt19937_64 rng_;
  std::string last_;
};

}  // namespace semsafe::fuzz
