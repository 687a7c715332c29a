// An OpenAI-compatible chat-completions server bound to 127.0.0.1 on an ephemeral port, run in a
// thread by the test or benchmark that owns it: scripted answers, artificial latency and faults
// (HTTP errors, Retry-After, truncated and malformed bodies), and a count of requests in flight.
// For tests and benchmarks only.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace httplib { class Server; }

namespace semsafe::llm::testing {

struct FakeRequest {
  int index = 0;                  // 0-based arrival order
  nlohmann::json body;            // parsed request body (null if it was not JSON)
  std::string raw_body;
  std::string authorization;      // the Authorization header as received
  std::chrono::steady_clock::time_point arrived;
};

struct FakeReply {
  int status = 200;
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  int delay_ms = 0;               // before answering (interrupted when the server stops)
  bool truncate = false;          // announce the full Content-Length, send half, drop the connection
};

using Responder = std::function<FakeReply(const FakeRequest&)>;

class FakeOpenAiServer {
 public:
  explicit FakeOpenAiServer(Responder responder, int worker_threads = 32);
  ~FakeOpenAiServer();
  FakeOpenAiServer(const FakeOpenAiServer&) = delete;
  FakeOpenAiServer& operator=(const FakeOpenAiServer&) = delete;

  int port() const { return port_; }
  std::string base_url() const;   // http://127.0.0.1:PORT/v1
  void stop();                    // idempotent; afterwards the port refuses connections
  void set_responder(Responder r);

  int request_count() const { return count_.load(); }
  int max_in_flight() const { return max_in_flight_.load(); }
  std::vector<FakeRequest> received() const;

 private:
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  int port_ = -1;
  std::atomic<bool> stopping_{false};
  std::atomic<int> count_{0}, in_flight_{0}, max_in_flight_{0};
  mutable std::mutex mutex_;
  Responder responder_;
  std::vector<FakeRequest> received_;
};

// 200 with one choice whose message content is `content` and the given finish_reason.
FakeReply chat_reply(const std::string& content, const std::string& finish_reason = "stop");

// What a model limited by the request's max_tokens sends: the whole content (finish_reason
// "stop") when it fits in max_tokens * chars_per_token characters, else that many characters of
// it with finish_reason "length".
FakeReply budgeted_reply(const FakeRequest& r, const std::string& content, int chars_per_token = 4);

// The final user message of a chat request parsed as JSON (the query the semsafe prompt asks);
// null if there is none or it is not JSON.
nlohmann::json final_request(const FakeRequest& r);

// The ground truth a scripted model answers from: what is "rotation", "caution" or a relation
// name; object is "" for rotation.
using Oracle = std::function<bool(const std::string& held, const std::string& object, const std::string& what)>;

// A correct answer (schema and names) to a semsafe request, decided by the oracle.
std::string oracle_answer(const nlohmann::json& request, const Oracle& oracle);

// A responder answering every request through the oracle after delay_ms.
Responder oracle_responder(Oracle oracle, int delay_ms = 0);

// A responder answering each distinct prompt "yes" (by the oracle's schema) its first `yes_votes`
// times and "no" after, whatever the order requests arrive in: k votes split yes_votes : k - yes_votes.
Responder split_votes_responder(int yes_votes);

// A port on 127.0.0.1 that nothing listens on (bound, then closed).
int closed_port();

}  // namespace semsafe::llm::testing
