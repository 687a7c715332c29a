#include "bench/runner/episode_video_log.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>
#include <unordered_map>

#include "bench/runner/episode_video.h"
#include "core/io.h"

namespace semsafe::runner::video {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct LineError : std::runtime_error { using std::runtime_error::runtime_error; };

double number(const nlohmann::json& row, const char* key) {
  if (!row.contains(key) || !row[key].is_number()) throw LineError(std::string("'") + key + "' must be a number");
  return row[key].get<double>();
}

std::array<double, 7> joints(const nlohmann::json& row) {
  if (!row.contains("q") || !row["q"].is_array() || row["q"].size() != 7)
    throw LineError("'q' must be an array of 7 numbers");
  std::array<double, 7> q{};
  for (int j = 0; j < 7; ++j) {
    const auto& v = row["q"][j];
    if (!v.is_number() || !std::isfinite(v.get<double>())) throw LineError("'q' must be an array of 7 numbers");
    q[j] = v.get<double>();
  }
  return q;
}

std::vector<std::string> strings(const nlohmann::json& row, const char* key) {
  std::vector<std::string> out;
  if (!row.contains(key)) return out;
  if (!row[key].is_array()) throw LineError(std::string("'") + key + "' must be an array of strings");
  for (const auto& v : row[key]) {
    if (!v.is_string()) throw LineError(std::string("'") + key + "' must be an array of strings");
    out.push_back(v.get<std::string>());
  }
  return out;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// A barrier logged as null could not be evaluated (NaN): it takes the minimum, as violated.
void add_to_minimum(KindMinimum& m, const std::string& name, double h) {
  const bool smaller = std::isnan(h) ? !std::isnan(m.h) : (!std::isnan(m.h) && h < m.h);
  if (!m.present || smaller) {
    m.h = h;
    m.name = name;
  }
  m.present = true;
}

LoggedStep parse_step(const nlohmann::json& row, const std::unordered_map<std::string, size_t>& groups) {
  if (!row.is_object()) throw LineError("must be a JSON object");
  LoggedStep s;
  s.t_s = number(row, "t");
  s.q = joints(row);
  if (row.contains("status")) {
    if (!row["status"].is_string()) throw LineError("'status' must be a string");
    s.status = row["status"].get<std::string>();
  }
  s.violates = strings(row, "violates");
  s.h_envelope.assign(groups.size(), kNaN);
  s.envelope_logged.assign(groups.size(), false);
  for (const auto& [key, value] : row.items()) {
    if (!starts_with(key, "h_")) continue;
    if (!value.is_number() && !value.is_null()) throw LineError("'" + key + "' must be a number or null");
    const double h = value.is_number() ? value.get<double>() : kNaN;
    for (int k = 0; k < kNumKinds; ++k)
      if (starts_with(key, kind_prefix(static_cast<BarrierKind>(k))))
        add_to_minimum(s.minimum[k], key.substr(std::string(kind_prefix(static_cast<BarrierKind>(k))).size()), h);
    const auto g = groups.find(key);
    if (g != groups.end()) {
      s.h_envelope[g->second] = h;
      s.envelope_logged[g->second] = true;
    }
  }
  return s;
}

}  // namespace

const char* kind_prefix(BarrierKind kind) {
  switch (kind) {
    case kSem: return "h_sem_";
    case kEnv: return "h_env_";
    case kSelf: return "h_self_";
    case kLim: return "h_lim_";
    case kNumKinds: break;
  }
  return "h_";
}

std::vector<LoggedStep> read_logged_steps(const std::string& path, const std::vector<std::string>& envelope_groups) {
  std::string text;
  try {
    text = core::read_text_file(path);
  } catch (const core::IoError& e) {
    throw VideoError(std::string(e.what()) + " (was the episode run with log_steps?)");
  }
  std::unordered_map<std::string, size_t> groups;
  for (size_t i = 0; i < envelope_groups.size(); ++i) groups.emplace(envelope_groups[i], i);

  std::vector<LoggedStep> steps;
  std::istringstream in(text);
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (line.empty() && in.peek() == std::char_traits<char>::eof()) break;   // the final newline
    nlohmann::json row;
    try {
      row = nlohmann::json::parse(line);
    } catch (const nlohmann::json::parse_error& e) {
      throw VideoError(where + "not valid JSON (" + e.what() + ")");
    }
    try {
      steps.push_back(parse_step(row, groups));
    } catch (const LineError& e) {
      throw VideoError(where + e.what());
    }
  }
  if (steps.empty()) throw VideoError(path + ": no steps");
  return steps;
}

}  // namespace semsafe::runner::video
