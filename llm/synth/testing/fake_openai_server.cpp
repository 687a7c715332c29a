#include "llm/synth/testing/fake_openai_server.h"

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <mutex>
#include <memory>
#include <map>
#include <chrono>
#include <stdexcept>

namespace semsafe::llm::testing {

using nlohmann::json;

FakeOpenAiServer::FakeOpenAiServer(Responder responder, int worker_threads)
    : server_(std::make_unique<httplib::Server>()), responder_(std::move(responder)) {
  server_->new_task_queue = [worker_threads] { return new httplib::ThreadPool(static_cast<size_t>(worker_threads)); };
  server_->Post("/v1/chat/completions", [this](const httplib::Request& req, httplib::Response& res) {
    const int now = ++in_flight_;
    for (int m = max_in_flight_.load(); now > m && !max_in_flight_.compare_exchange_weak(m, now);) {
    }
    FakeRequest fr;
    fr.index = count_++;
    fr.arrived = std::chrono::steady_clock::now();
    fr.raw_body = req.body;
    fr.body = json::parse(req.body, nullptr, false);
    if (fr.body.is_discarded()) fr.body = nullptr;
    fr.authorization = req.get_header_value("Authorization");
    Responder responder;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      received_.push_back(fr);
      responder = responder_;
    }
    FakeReply reply = responder(fr);
    for (int waited = 0; waited < reply.delay_ms && !stopping_; waited += 5)
      std::this_thread::sleep_for(std::chrono::milliseconds(std::min(5, reply.delay_ms - waited)));
    res.status = reply.status;
    for (const auto& [k, v] : reply.headers) res.set_header(k, v);
    if (reply.truncate) {
      auto body = std::make_shared<std::string>(reply.body);
      res.set_content_provider(body->size(), "application/json",
                               [body](size_t offset, size_t, httplib::DataSink& sink) {
                                 if (offset == 0) sink.write(body->data(), body->size() / 2);
                                 return false;   // abort: the client sees a short body
                               });
    } else {
      res.set_content(reply.body, "application/json");
    }
    --in_flight_;
  });
  // httplib listens with a backlog of 5: a burst of connections beyond that waits for a SYN
  // retransmission (1 s), which would hide the client's concurrency. Keep the socket to widen it.
  server_->set_tcp_nodelay(true);   // otherwise Nagle + delayed ACK add ~40 ms per response
  int listen_fd = -1;
  server_->set_socket_options([&listen_fd](int fd) {
    httplib::default_socket_options(fd);
    listen_fd = fd;
  });
  port_ = server_->bind_to_any_port("127.0.0.1");
  if (port_ <= 0) throw std::runtime_error("fake OpenAI server: cannot bind 127.0.0.1");
  if (listen_fd >= 0) ::listen(listen_fd, 512);
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  // stop() is a no-op until the accept loop runs, so do not hand out a server that cannot stop.
  while (!server_->is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

FakeOpenAiServer::~FakeOpenAiServer() { stop(); }

void FakeOpenAiServer::stop() {
  stopping_ = true;
  if (thread_.joinable()) {
    server_->stop();
    thread_.join();
  }
}

std::string FakeOpenAiServer::base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }

void FakeOpenAiServer::set_responder(Responder r) {
  std::lock_guard<std::mutex> lock(mutex_);
  responder_ = std::move(r);
}

std::vector<FakeRequest> FakeOpenAiServer::received() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return received_;
}

FakeReply chat_reply(const std::string& content, const std::string& finish_reason) {
  FakeReply r;
  r.body = json{{"id", "chatcmpl-fake"},
                {"object", "chat.completion"},
                {"choices", json::array({{{"index", 0},
                                          {"message", {{"role", "assistant"}, {"content", content}}},
                                          {"finish_reason", finish_reason}}})}}
               .dump();
  return r;
}

FakeReply budgeted_reply(const FakeRequest& r, const std::string& content, int chars_per_token) {
  const long max_tokens = r.body.is_object() && r.body.contains("max_tokens") && r.body["max_tokens"].is_number_integer()
                              ? r.body["max_tokens"].get<long>()
                              : 0;
  const std::size_t room = static_cast<std::size_t>(std::max(0L, max_tokens) * chars_per_token);
  if (content.size() <= room) return chat_reply(content, "stop");
  return chat_reply(content.substr(0, room), "length");
}

json final_request(const FakeRequest& r) {
  if (!r.body.is_object() || !r.body.contains("messages") || !r.body["messages"].is_array() ||
      r.body["messages"].empty())
    return nullptr;
  const json& last = r.body["messages"].back();
  if (!last.contains("content") || !last["content"].is_string()) return nullptr;
  json j = json::parse(last["content"].get<std::string>(), nullptr, false);
  return j.is_discarded() ? json(nullptr) : j;
}

std::string oracle_answer(const json& request, const Oracle& oracle) {
  const std::string task = request.value("task", "");
  const std::string held = request.value("held_object", "");
  if (task == "unsafe_relation") {
    const std::string object = request.value("scene_object", "");
    const std::string rel = request.value("relation", "");
    return json{{"scene_object", object}, {"relation", rel}, {"unsafe", oracle(held, object, rel)}}.dump();
  }
  if (task == "caution") {
    const std::string object = request.value("scene_object", "");
    return json{{"scene_object", object}, {"caution", oracle(held, object, "caution")}}.dump();
  }
  if (task == "pose_constraint")
    return json{{"held_object", held}, {"constrained_rotation", oracle(held, "", "rotation")}}.dump();
  if (task == "full_semantic_context") {
    json objects = json::array();
    for (const auto& o : request.value("scene_objects", json::array())) {
      const std::string object = o.get<std::string>();
      json unsafe = json::array();
      for (const auto& r : request.value("relations", json::array()))
        if (oracle(held, object, r.get<std::string>())) unsafe.push_back(r);
      objects.push_back({{"scene_object", object}, {"unsafe_relations", unsafe}, {"caution", oracle(held, object, "caution")}});
    }
    return json{{"held_object", held}, {"objects", objects}, {"constrained_rotation", oracle(held, "", "rotation")}}.dump();
  }
  return "{}";
}

Responder oracle_responder(Oracle oracle, int delay_ms) {
  return [oracle = std::move(oracle), delay_ms](const FakeRequest& r) {
    FakeReply reply = chat_reply(oracle_answer(final_request(r), oracle));
    reply.delay_ms = delay_ms;
    return reply;
  };
}

Responder split_votes_responder(int yes_votes) {
  auto counts = std::make_shared<std::map<std::string, int>>();
  auto mutex = std::make_shared<std::mutex>();
  return [=](const FakeRequest& r) {
    const nlohmann::json q = final_request(r);
    int n;
    {
      std::lock_guard<std::mutex> lock(*mutex);
      n = (*counts)[q.dump()]++;
    }
    const bool yes = n < yes_votes;
    return chat_reply(oracle_answer(q, [yes](auto&&...) { return yes; }));
  };
}

int closed_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("closed_port: socket() failed");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    ::close(fd);
    throw std::runtime_error("closed_port: bind() failed");
  }
  ::close(fd);
  return ntohs(addr.sin_port);
}

}  // namespace semsafe::llm::testing
