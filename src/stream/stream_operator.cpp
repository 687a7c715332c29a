#include "stream/stream_operator.h"

#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <stdexcept>
#include <zmq.hpp>

#include "core/key_check.h"
#include "robot/backend_config.h"

namespace semsafe::stream {
namespace {

// Above the protocol's bound, so that an over-long command is read and refused with a reason;
// far larger ones make libzmq drop the peer instead of buffering them.
constexpr std::int64_t kSocketMaxMessageBytes = 1 << 20;

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g s", s);
  return buf;
}

// libzmq binds an ipc path by unlinking whatever is there, so a second episode on the same
// endpoint would silently take the first one's clients. A path where something still accepts
// connections is refused; a leftover of a dead process is removed.
void claim_ipc_path(const std::string& endpoint) {
  if (endpoint.rfind("ipc://", 0) != 0) return;
  const std::string path = endpoint.substr(6);
  if (access(path.c_str(), F_OK) != 0) return;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof addr.sun_path)
    throw robot::ConfigError("stream.endpoint '" + core::one_line(endpoint, 80) + "': path too long for a unix socket");
  path.copy(addr.sun_path, path.size());
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  const bool live = fd >= 0 && ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  if (fd >= 0) ::close(fd);
  if (live)
    throw robot::ConfigError("stream.endpoint '" + core::one_line(endpoint, 80) +
                             "': another process is listening there (another episode?)");
  ::unlink(path.c_str());
}

}  // namespace

struct StreamOperator::Socket {
  zmq::context_t context{1};
  zmq::socket_t socket{context, zmq::socket_type::rep};
};

nlohmann::json to_json(const StreamStats& s) {
  return {{"accepted", s.accepted},
          {"rejected", s.rejected},
          {"stale", s.stale},
          {"timeouts", s.timeouts},
          {"steps_without_command", s.steps_without_command},
          {"client_stops", s.client_stops},
          {"last_stop_reason", s.last_stop_reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.last_stop_reason)}};
}

void check_endpoint(const StreamSettings& settings) {
  StreamSettings quiet = settings;
  quiet.endpoint = resolved_endpoint(settings);
  zmq::context_t context{1};
  zmq::socket_t socket{context, zmq::socket_type::rep};
  claim_ipc_path(quiet.endpoint);
  try {
    socket.set(zmq::sockopt::linger, 0);
    socket.bind(quiet.endpoint);
  } catch (const zmq::error_t& e) {
    throw robot::ConfigError("stream.endpoint '" + core::one_line(quiet.endpoint, 80) + "': cannot bind (" + e.what() + ")");
  }
}

void check_timing(const StreamSettings& settings, bool real_arm, double control_period_s, double watchdog_s) {
  if (!real_arm || settings.timeout_s + control_period_s < watchdog_s) return;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "stream.timeout_s: %.3g s would hold the real arm's loop past the real-time watchdog (%.3g s) "
                "while waiting for a command; use less than %.3g s (watchdog_s - control period)",
                settings.timeout_s, watchdog_s, watchdog_s - control_period_s);
  throw robot::ConfigError(buf);
}

double StreamOperator::monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

StreamOperator::StreamOperator(const StreamSettings& settings, Clock clock)
    : settings_(settings), clock_(clock ? std::move(clock) : Clock(&StreamOperator::monotonic_s)),
      socket_(std::make_unique<Socket>()) {
  const std::string wanted = resolved_endpoint(settings_);
  claim_ipc_path(wanted);
  try {
    socket_->socket.set(zmq::sockopt::linger, 0);
    socket_->socket.set(zmq::sockopt::maxmsgsize, kSocketMaxMessageBytes);
    socket_->socket.bind(wanted);
    endpoint_ = socket_->socket.get(zmq::sockopt::last_endpoint);
  } catch (const zmq::error_t& e) {
    throw robot::ConfigError("stream.endpoint '" + core::one_line(wanted, 80) + "': cannot bind (" + e.what() + ")");
  }
  spdlog::info("stream: listening on {} (timeout {}, max age {})", endpoint_, seconds_text(settings_.timeout_s),
               settings_.max_age_s > 0 ? seconds_text(settings_.max_age_s) : std::string("unchecked"));
}

StreamOperator::~StreamOperator() {
  // A command taken by a step whose outcome never came (the loop ended): the client still gets
  // an answer rather than waiting on a REQ socket for ever.
  if (pending_seq_) {
    try {
      reply(rejected_reply(pending_seq_, step_, Rejection::kFields, "episode ended before the step was done"));
    } catch (...) {
    }
  }
}

void StreamOperator::set_group_names(std::vector<std::string> reported, std::vector<std::string> acting) {
  reported_names_ = std::move(reported);
  acting_names_ = std::move(acting);
}

double StreamOperator::wait_s() const {
  if (idle_) return settings_.idle_wait_s;
  return got_first_ ? settings_.timeout_s : settings_.first_timeout_s;
}

loop::Command StreamOperator::stop(std::string reason) {
  stats_.last_stop_reason = reason;
  loop::Command c;
  c.kind = loop::Command::Kind::kStop;
  c.reason = std::move(reason);
  return c;
}

void StreamOperator::reply(const nlohmann::json& j) {
  const std::string text = j.dump();
  try {
    if (!socket_->socket.send(zmq::buffer(text), zmq::send_flags::dontwait))
      spdlog::warn("stream: reply to seq {} not sent (client not reading)", j.value("seq", nlohmann::json()).dump());
  } catch (const zmq::error_t& e) {
    spdlog::warn("stream: reply not sent ({})", e.what());
  }
}

loop::Command StreamOperator::command(const loop::Observation& obs, double /*dt_s*/) {
  if (pending_seq_) {   // outcome() was not called for the last step: answer before reading again
    reply(rejected_reply(pending_seq_, step_, Rejection::kFields, "the step of this command reported no outcome"));
    pending_seq_.reset();
  }
  step_ = obs.step;
  const double wait = wait_s();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait);
  zmq::socket_t& sock = socket_->socket;
  for (;;) {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    zmq::message_t msg;
    bool multipart = false;
    try {
      zmq::pollitem_t item{sock.handle(), 0, ZMQ_POLLIN, 0};
      zmq::poll(&item, 1, std::max(left, std::chrono::milliseconds(0)));
      if (!(item.revents & ZMQ_POLLIN)) break;
      if (!sock.recv(msg, zmq::recv_flags::dontwait)) continue;
      while (msg.more()) {   // drain: REP answers the whole request once
        multipart = true;
        zmq::message_t rest;
        if (!sock.recv(rest, zmq::recv_flags::dontwait)) break;
        msg.move(rest);
      }
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR) continue;   // a signal: wait on until the deadline
      throw std::runtime_error("stream " + endpoint_ + ": step " + std::to_string(step_) + ": " + e.what());
    }
    const ParseResult parsed = multipart ? ParseResult{std::nullopt, Rejection::kMalformed, std::nullopt,
                                                       "a command is one message part"}
                                         : parse_request(msg.to_string_view());
    std::optional<OrderAndAge> refused;
    if (parsed.request)
      refused = check_order_and_age(*parsed.request, last_seq_, clock_(), settings_.max_age_s, settings_.future_tolerance_s);
    else
      refused = OrderAndAge{parsed.rejection, parsed.reason};
    if (refused) {
      reply(rejected_reply(parsed.seq, step_, refused->rejection, refused->reason));
      if (refused->rejection == Rejection::kStale) {
        // A lagging link: stop now rather than wait for a fresher one.
        ++stats_.stale;
        spdlog::warn("stream: step {}: stale command refused: {}", step_, refused->reason);
        return stop("stale command: " + refused->reason);
      }
      ++stats_.rejected;
      if (stats_.rejected <= 10 || stats_.rejected % 100 == 0)
        spdlog::warn("stream: step {}: message refused ({}): {} [{} refused so far]", step_, to_string(refused->rejection),
                     refused->reason, stats_.rejected);
      continue;
    }
    const Request& r = *parsed.request;
    last_seq_ = r.seq;
    pending_seq_ = r.seq;
    pending_age_s_ = clock_() - r.t_send_s;
    ++stats_.accepted;
    if (idle_) spdlog::info("stream: step {}: commands again (seq {})", step_, r.seq);
    got_first_ = true;
    idle_ = false;
    if (r.command.kind == loop::Command::Kind::kStop) {
      ++stats_.client_stops;
      stats_.last_stop_reason = r.command.reason;
    }
    return r.command;
  }
  ++stats_.steps_without_command;
  if (idle_) return stop(stats_.last_stop_reason);
  ++stats_.timeouts;
  idle_ = true;
  const std::string why = std::string(got_first_ ? "no valid command within " : "no first command within ") +
                          seconds_text(wait) + " (client gone?)";
  spdlog::warn("stream: step {}: {}: stopping", step_, why);
  return stop(why);
}

void StreamOperator::outcome(const loop::StepRecord& record) {
  if (!pending_seq_) return;
  KindMinima h{};
  if (record.reported_h) h = kind_minima(reported_names_, *record.reported_h);
  else if (record.filter_result) h = kind_minima(acting_names_, record.filter_result->group_h);
  else h = kind_minima({}, {});
  reply(accepted_reply(*pending_seq_, record, h, pending_age_s_));
  pending_seq_.reset();
}

}  // namespace semsafe::stream
