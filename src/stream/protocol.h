// The stream protocol, version 1 (src/stream/PROTOCOL.md): parsing and validating one command
// message from another process, and writing the replies. Pure functions with no socket, so that
// every rejection reason is testable on its own; StreamOperator (stream_operator.h) carries them
// over ZeroMQ.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "loop/control_loop.h"

namespace semsafe::stream {

inline constexpr int kProtocolVersion = 1;
// Bounds of a twist's norms: far above what the FR3 can follow, so they only catch nonsense
// (a unit mistake, mm/s for m/s) before it reaches differential IK.
inline constexpr double kMaxLinearSpeed_m_s = 3.0;
inline constexpr double kMaxAngularSpeed_rad_s = 2.5;
// Longest message read (bytes); a command is about 150.
inline constexpr std::size_t kMaxMessageBytes = 4096;

// Why a message was refused; the reply carries to_string() as "error" and a one-line "reason".
enum class Rejection : std::uint8_t {
  kMalformed,     // not JSON, not an object, too long or too deep
  kVersion,       // "v" missing or not kProtocolVersion
  kFields,        // a required field missing, an unknown one, or not exactly one of twist/dq/stop
  kType,          // a field of the wrong type or length
  kNonFinite,     // a NaN or infinite number
  kOutOfRange,    // |dq_i| > fr3::kDqMax[i], twist norms beyond the bounds above, seq < 0
  kSequence,      // seq not above the last accepted one (repeated or out of order)
  kStale,         // older than max_age_s, or sent from the receiver's future
};
const char* to_string(Rejection r);   // "malformed", "version", "fields", "type", "non_finite", ...

// A message that passed every check.
struct Request {
  std::uint64_t seq = 0;
  double t_send_s = 0;        // sender's CLOCK_MONOTONIC, seconds
  loop::Command command;      // twist, joint velocity, or stop (the client's own "stop")
};

struct ParseResult {
  std::optional<Request> request;   // set when valid
  Rejection rejection = Rejection::kMalformed;
  std::optional<std::uint64_t> seq;   // the message's seq when it could be read (for the reply)
  std::string reason;               // one line, when rejected
};

// Checks everything but age and order: those need the receiver's state (check_order_and_age).
ParseResult parse_request(std::string_view text);

// Age and order of a valid request against the receiver: seq must exceed last_seq (if any); the
// age now_s - t_send_s must be at most max_age_s (max_age_s <= 0: not checked) and not below
// -future_tolerance_s. Returns the rejection, or nullopt when the request is usable.
struct OrderAndAge {
  Rejection rejection;
  std::string reason;
};
std::optional<OrderAndAge> check_order_and_age(const Request& request, std::optional<std::uint64_t> last_seq,
                                               double now_s, double max_age_s, double future_tolerance_s);

// Smallest h per kind (filter/safety_filter.h): +inf when a kind has no group (written as null), a
// NaN h as violated (-inf, written as "nan").
using filter::KindMinima;
using filter::kind_minima;

// The reply to an accepted command, after its step: what was sent and why.
nlohmann::json accepted_reply(std::uint64_t seq, const loop::StepRecord& record, const KindMinima& h,
                              double age_s);
// The reply to a refused message (seq null when unreadable) at step `step`.
nlohmann::json rejected_reply(std::optional<std::uint64_t> seq, int step, Rejection r, const std::string& reason);

}  // namespace semsafe::stream
