#include "stream/protocol.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/fr3_spec.h"
#include "core/key_check.h"

namespace semsafe::stream {
namespace {

using loop::Vector7d;
constexpr double kInf = std::numeric_limits<double>::infinity();


ParseResult reject(Rejection r, std::string reason, std::optional<std::uint64_t> seq = std::nullopt) {
  ParseResult p;
  p.rejection = r;
  p.reason = std::move(reason);
  p.seq = seq;
  return p;
}

// A finite number array of exactly n entries into out; the rejection when it is not one.
std::optional<ParseResult> read_array(const nlohmann::json& j, const char* key, std::size_t n, double* out,
                                      std::optional<std::uint64_t> seq) {
  const nlohmann::json& a = j.at(key);
  if (!a.is_array() || a.size() != n)
    return reject(Rejection::kType, std::string("'") + key + "' must be an array of " + std::to_string(n) + " numbers", seq);
  for (std::size_t i = 0; i < n; ++i) {
    if (!a[i].is_number())
      return reject(Rejection::kType, std::string("'") + key + "'[" + std::to_string(i) + "] must be a number", seq);
    out[i] = a[i].get<double>();
    if (!std::isfinite(out[i]))
      return reject(Rejection::kNonFinite, std::string("'") + key + "'[" + std::to_string(i) + "] is not finite", seq);
  }
  return std::nullopt;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

nlohmann::json json_h(double v) {
  if (std::isnan(v) || v == -kInf) return "nan";
  if (v == kInf) return nullptr;
  return v;
}

nlohmann::json to_array(const Vector7d& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 7; ++i) a.push_back(v[i]);
  return a;
}

ParseResult parse_command_fields(const nlohmann::json& j, std::uint64_t seq) {
  const int kinds = static_cast<int>(j.contains("twist")) + static_cast<int>(j.contains("dq")) +
                    static_cast<int>(j.contains("stop"));
  if (kinds != 1) return reject(Rejection::kFields, "exactly one of 'twist', 'dq', 'stop' is required", seq);
  if (!j.contains("t_send_s")) return reject(Rejection::kFields, "'t_send_s' is missing", seq);
  if (!j["t_send_s"].is_number()) return reject(Rejection::kType, "'t_send_s' must be a number (seconds)", seq);
  ParseResult p;
  p.seq = seq;
  Request r;
  r.seq = seq;
  r.t_send_s = j["t_send_s"].get<double>();
  if (!std::isfinite(r.t_send_s)) return reject(Rejection::kNonFinite, "'t_send_s' is not finite", seq);
  if (j.contains("twist")) {
    double t[6];
    if (auto bad = read_array(j, "twist", 6, t, seq)) return *bad;
    r.command.kind = loop::Command::Kind::kTwist;
    r.command.twist.linear = Eigen::Vector3d(t[0], t[1], t[2]);
    r.command.twist.angular = Eigen::Vector3d(t[3], t[4], t[5]);
    if (r.command.twist.linear.norm() > kMaxLinearSpeed_m_s)
      return reject(Rejection::kOutOfRange, "'twist' linear speed " + number(r.command.twist.linear.norm()) +
                                                " m/s above " + number(kMaxLinearSpeed_m_s), seq);
    if (r.command.twist.angular.norm() > kMaxAngularSpeed_rad_s)
      return reject(Rejection::kOutOfRange, "'twist' angular speed " + number(r.command.twist.angular.norm()) +
                                                " rad/s above " + number(kMaxAngularSpeed_rad_s), seq);
  } else if (j.contains("dq")) {
    double dq[7];
    if (auto bad = read_array(j, "dq", 7, dq, seq)) return *bad;
    for (int i = 0; i < 7; ++i)
      if (std::abs(dq[i]) > fr3::kDqMax[i])
        return reject(Rejection::kOutOfRange, "'dq'[" + std::to_string(i) + "] = " + number(dq[i]) +
                                                  " rad/s beyond the FR3 limit " + number(fr3::kDqMax[i]), seq);
    r.command.kind = loop::Command::Kind::kJointVelocity;
    r.command.dq = Eigen::Map<const Vector7d>(dq);
  } else {
    if (!j["stop"].is_string()) return reject(Rejection::kType, "'stop' must be a string (the reason)", seq);
    r.command.kind = loop::Command::Kind::kStop;
    r.command.reason = "client asked to stop: " + core::one_line(j["stop"].get<std::string>(), 80);
  }
  p.request = std::move(r);
  return p;
}

}  // namespace

const char* to_string(Rejection r) {
  switch (r) {
    case Rejection::kMalformed: return "malformed";
    case Rejection::kVersion: return "version";
    case Rejection::kFields: return "fields";
    case Rejection::kType: return "type";
    case Rejection::kNonFinite: return "non_finite";
    case Rejection::kOutOfRange: return "out_of_range";
    case Rejection::kSequence: return "sequence";
    case Rejection::kStale: return "stale";
  }
  return "?";
}


ParseResult parse_request(std::string_view text) {
  if (text.size() > kMaxMessageBytes)
    return reject(Rejection::kMalformed, "message of " + std::to_string(text.size()) + " bytes, longer than " +
                                             std::to_string(kMaxMessageBytes));
  nlohmann::json j;
  try {
    j = core::parse_json_strict(std::string(text));
  } catch (const std::exception& e) {
    return reject(Rejection::kMalformed, "not valid JSON (" + core::one_line(e.what(), 100) + ")");
  }
  if (!j.is_object()) return reject(Rejection::kMalformed, "must be a JSON object");
  if (core::json_depth(j) > 3) return reject(Rejection::kMalformed, "nested deeper than a command");
  if (!j.contains("v")) return reject(Rejection::kVersion, "'v' (protocol version) is missing");
  if (!j["v"].is_number_integer() || j["v"].get<std::int64_t>() != kProtocolVersion)
    return reject(Rejection::kVersion, "'v' must be " + std::to_string(kProtocolVersion) + " (got " +
                                           core::one_line(j["v"].dump(), 40) + ")");
  if (const auto unknown = core::unknown_key_in(j, {"v", "seq", "t_send_s", "twist", "dq", "stop"}))
    return reject(Rejection::kFields, *unknown);
  if (!j.contains("seq")) return reject(Rejection::kFields, "'seq' is missing");
  if (!j["seq"].is_number_integer()) return reject(Rejection::kType, "'seq' must be an integer");
  if (j["seq"].is_number_unsigned() == false && j["seq"].get<std::int64_t>() < 0)
    return reject(Rejection::kOutOfRange, "'seq' must not be negative");
  return parse_command_fields(j, j["seq"].get<std::uint64_t>());
}

std::optional<OrderAndAge> check_order_and_age(const Request& request, std::optional<std::uint64_t> last_seq,
                                               double now_s, double max_age_s, double future_tolerance_s) {
  if (last_seq && request.seq <= *last_seq)
    return OrderAndAge{Rejection::kSequence, "seq " + std::to_string(request.seq) + " not above the last accepted " +
                                                 std::to_string(*last_seq) + (request.seq == *last_seq ? " (repeated)" : " (out of order)")};
  const double age_s = now_s - request.t_send_s;
  if (age_s < -future_tolerance_s)
    return OrderAndAge{Rejection::kStale, "t_send_s " + number(-age_s) +
                                              " s in the receiver's future (not the same host's CLOCK_MONOTONIC?)"};
  if (max_age_s > 0 && age_s > max_age_s)
    return OrderAndAge{Rejection::kStale, "command " + number(age_s) + " s old, above max_age_s " + number(max_age_s)};
  return std::nullopt;
}

nlohmann::json accepted_reply(std::uint64_t seq, const loop::StepRecord& record, const KindMinima& h, double age_s) {
  nlohmann::json j = {{"v", kProtocolVersion},
                      {"seq", seq},
                      {"step", record.obs.step},
                      {"t_s", record.obs.t_s},
                      {"accepted", true},
                      {"age_s", age_s},
                      {"command", loop::to_string(record.command_kind)},
                      {"status", loop::to_string(record.status)},
                      {"enforced", record.enforced},
                      {"u_cmd", to_array(record.u_cmd)},
                      {"u_sent", to_array(record.u_sent)},
                      {"h_min", {{"sem", json_h(h.sem)}, {"env", json_h(h.env)}, {"self", json_h(h.self)}, {"lim", json_h(h.lim)}}}};
  if (record.operator_stop) j["stop_reason"] = record.stop_reason;
  if (record.filter_result && record.status != loop::StepStatus::kCertified && record.status != loop::StepStatus::kUnfiltered)
    j["filter_reason"] = record.filter_result->reason;
  return j;
}

nlohmann::json rejected_reply(std::optional<std::uint64_t> seq, int step, Rejection r, const std::string& reason) {
  return {{"v", kProtocolVersion}, {"seq", seq ? nlohmann::json(*seq) : nlohmann::json(nullptr)},
          {"step", step}, {"accepted", false}, {"error", to_string(r)}, {"reason", reason}};
}

}  // namespace semsafe::stream
