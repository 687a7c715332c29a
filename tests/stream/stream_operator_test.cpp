// The stream operator over a real ZeroMQ socket, with a REQ client in the test: every command is
// answered, refused messages never become commands, silence and stale commands become stops, a
// dead client does not hang the episode. Timeouts are short real waits; ages use a fake clock.
#include "stream/stream_operator.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <zmq.hpp>

#include "robot/backend_config.h"
#include "support/test_data.h"

namespace semsafe::stream {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// REQ: one request at a time, as the Python client. DEALER: several in flight, in order (the
// empty frame is the envelope REP expects).
class Client {
 public:
  explicit Client(const std::string& endpoint, zmq::socket_type type = zmq::socket_type::req)
      : dealer_(type == zmq::socket_type::dealer), socket_(context_, type) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.set(zmq::sockopt::rcvtimeo, 2000);
    socket_.connect(endpoint);
  }
  void send(const std::string& text) {
    if (dealer_) socket_.send(zmq::message_t(), zmq::send_flags::sndmore);
    socket_.send(zmq::buffer(text), zmq::send_flags::none);
  }
  nlohmann::json receive() {
    zmq::message_t m;
    if (dealer_ && !socket_.recv(m)) return nullptr;
    if (!socket_.recv(m)) return nullptr;
    return nlohmann::json::parse(m.to_string());
  }

 private:
  zmq::context_t context_{1};
  bool dealer_;
  zmq::socket_t socket_;
};

struct StreamOperatorTest : ::testing::Test {
  test::TempDir dir;
  double now_s = 100.0;   // the receiver's clock for the age check
  StreamSettings settings;
  StreamOperatorTest() {
    settings.endpoint = "ipc://" + dir.file("s.sock");
    settings.timeout_s = 0.05;
    settings.first_timeout_s = 0.05;
    settings.max_age_s = 0.1;
    settings.idle_wait_s = 0.05;   // a message sent just before a step has time to arrive
  }
  std::unique_ptr<StreamOperator> make() {
    return std::make_unique<StreamOperator>(settings, [this] { return now_s; });
  }
  static loop::Observation at_step(int step) {
    loop::Observation o;
    o.step = step;
    return o;
  }
  static std::string twist(int seq, double t_send_s, double vx = 0.1) {
    return R"({"v":1,"seq":)" + std::to_string(seq) + R"(,"t_send_s":)" + std::to_string(t_send_s) + R"(,"twist":[)" +
           std::to_string(vx) + ",0,0,0,0,0]}";
  }
};

TEST_F(StreamOperatorTest, AnswersAnAcceptedCommandAfterItsStepWithWhatWasSent) {
  auto op = make();
  op->set_group_names({"h_sem_laptop_above", "h_env_table", "h_self_a", "h_lim_q1"}, {});
  Client c(op->endpoint());
  c.send(twist(1, 99.99, 0.2));
  const loop::Command cmd = op->command(at_step(0), 1.0 / 45);
  ASSERT_EQ(cmd.kind, loop::Command::Kind::kTwist);
  EXPECT_DOUBLE_EQ(cmd.twist.linear.x(), 0.2);

  loop::StepRecord rec;
  rec.obs.step = 0;
  rec.status = loop::StepStatus::kCertified;
  rec.u_sent[0] = 0.05;
  const std::vector<double> h = {0.3, 0.2, 0.1, 0.4};
  rec.reported_h = &h;
  op->outcome(rec);
  const nlohmann::json r = c.receive();
  ASSERT_FALSE(r.is_null()) << "no reply";
  EXPECT_EQ(r["accepted"], true);
  EXPECT_EQ(r["seq"], 1);
  EXPECT_EQ(r["status"], "certified");
  EXPECT_DOUBLE_EQ(r["u_sent"][0].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(r["h_min"]["self"].get<double>(), 0.1);
  EXPECT_NEAR(r["age_s"].get<double>(), 0.01, 1e-9);
  EXPECT_EQ(op->stats().accepted, 1);
}

TEST_F(StreamOperatorTest, ARefusedMessageIsAnsweredAtOnceAndTheStepWaitsForAValidOne) {
  auto op = make();
  Client c(op->endpoint(), zmq::socket_type::dealer);
  c.send(R"({"v":1,"seq":1,"t_send_s":100,"dq":[9,0,0,0,0,0,0]})");
  c.send(twist(2, 100.0));
  const loop::Command cmd = op->command(at_step(0), 1.0 / 45);
  EXPECT_EQ(cmd.kind, loop::Command::Kind::kTwist) << "the refused dq never became the command";
  const nlohmann::json r = c.receive();
  EXPECT_EQ(r["accepted"], false);
  EXPECT_EQ(r["error"], "out_of_range");
  EXPECT_EQ(r["step"], 0);
  op->outcome(loop::StepRecord{});
  EXPECT_EQ(c.receive()["seq"], 2);
  EXPECT_EQ(op->stats().rejected, 1);
  EXPECT_EQ(op->stats().accepted, 1);
}

TEST_F(StreamOperatorTest, OnlyRefusedMessagesWithinTheTimeoutMakeAStop) {
  auto op = make();
  Client c(op->endpoint());
  c.send("not json");
  const loop::Command cmd = op->command(at_step(0), 1.0 / 45);
  EXPECT_EQ(cmd.kind, loop::Command::Kind::kStop);
  EXPECT_EQ(c.receive()["error"], "malformed");
  EXPECT_EQ(op->stats().rejected, 1);
  EXPECT_EQ(op->stats().timeouts, 1);
}

TEST_F(StreamOperatorTest, SilenceStopsAfterTheTimeoutThenLaterStepsDoNotWait) {
  settings.timeout_s = 0.3;
  settings.first_timeout_s = 0.3;
  settings.idle_wait_s = 0;
  auto op = make();
  const auto t0 = Clock::now();
  const loop::Command first = op->command(at_step(0), 1.0 / 45);
  const double waited_s = seconds_since(t0);
  EXPECT_EQ(first.kind, loop::Command::Kind::kStop);
  EXPECT_NE(first.reason.find("no first command within 0.3 s"), std::string::npos) << first.reason;
  EXPECT_GE(waited_s, 0.29);
  EXPECT_LT(waited_s, 1.0);
  const auto t1 = Clock::now();
  for (int k = 1; k <= 20; ++k) EXPECT_EQ(op->command(at_step(k), 1.0 / 45).kind, loop::Command::Kind::kStop);
  EXPECT_LT(seconds_since(t1), 0.2) << "a gone client must not hold every step for the timeout";
  EXPECT_EQ(op->stats().timeouts, 1);
  EXPECT_EQ(op->stats().steps_without_command, 21);
}

TEST_F(StreamOperatorTest, ACommandAfterSilenceResumesTheStream) {
  auto op = make();
  EXPECT_EQ(op->command(at_step(0), 1.0 / 45).kind, loop::Command::Kind::kStop);
  Client c(op->endpoint());
  c.send(twist(1, 100.0));
  EXPECT_EQ(op->command(at_step(1), 1.0 / 45).kind, loop::Command::Kind::kTwist);
  op->outcome(loop::StepRecord{});
  EXPECT_EQ(c.receive()["accepted"], true);
  // Silent again: a second timeout is counted.
  EXPECT_EQ(op->command(at_step(2), 1.0 / 45).kind, loop::Command::Kind::kStop);
  EXPECT_EQ(op->stats().timeouts, 2);
}

TEST_F(StreamOperatorTest, TheFirstCommandMayTakeLongerThanTheOthers) {
  settings.first_timeout_s = 0.4;
  settings.timeout_s = 0.05;
  auto op = make();
  const auto t0 = Clock::now();
  op->command(at_step(0), 1.0 / 45);
  EXPECT_GE(seconds_since(t0), 0.39);
}

TEST_F(StreamOperatorTest, AStaleCommandStopsItsStepAtOnce) {
  auto op = make();
  Client c(op->endpoint());
  now_s = 100.5;
  c.send(twist(1, 100.0));
  const loop::Command cmd = op->command(at_step(4), 1.0 / 45);
  EXPECT_EQ(cmd.kind, loop::Command::Kind::kStop);
  EXPECT_NE(cmd.reason.find("stale"), std::string::npos) << cmd.reason;
  const nlohmann::json r = c.receive();
  EXPECT_EQ(r["error"], "stale");
  EXPECT_EQ(r["seq"], 1);
  EXPECT_EQ(r["step"], 4);
  EXPECT_EQ(op->stats().stale, 1);
  EXPECT_EQ(op->stats().timeouts, 0);
}

TEST_F(StreamOperatorTest, RepeatedOrOlderSequenceNumbersAreRefused) {
  auto op = make();
  Client c(op->endpoint());
  c.send(twist(5, 100.0));
  ASSERT_EQ(op->command(at_step(0), 1.0 / 45).kind, loop::Command::Kind::kTwist);
  op->outcome(loop::StepRecord{});
  c.receive();
  for (int seq : {5, 3}) {
    c.send(twist(seq, 100.0));
    EXPECT_EQ(op->command(at_step(1), 1.0 / 45).kind, loop::Command::Kind::kStop) << seq;
    EXPECT_EQ(c.receive()["error"], "sequence");
  }
  EXPECT_EQ(op->stats().rejected, 2);
}

TEST_F(StreamOperatorTest, TheClientsOwnStopIsACommandWithItsReason) {
  auto op = make();
  Client c(op->endpoint());
  c.send(R"({"v":1,"seq":1,"t_send_s":100,"stop":"done"})");
  const loop::Command cmd = op->command(at_step(0), 1.0 / 45);
  EXPECT_EQ(cmd.kind, loop::Command::Kind::kStop);
  EXPECT_NE(cmd.reason.find("client asked to stop: done"), std::string::npos);
  EXPECT_EQ(op->stats().client_stops, 1);
}

TEST_F(StreamOperatorTest, ACommandWhoseStepNeverEndedIsStillAnswered) {
  auto op = make();
  Client c(op->endpoint());
  c.send(twist(1, 100.0));
  op->command(at_step(0), 1.0 / 45);
  op.reset();   // the loop ended without outcome()
  const nlohmann::json r = c.receive();
  ASSERT_FALSE(r.is_null());
  EXPECT_EQ(r["accepted"], false);
  EXPECT_NE(r["reason"].get<std::string>().find("episode ended"), std::string::npos);
}

TEST_F(StreamOperatorTest, ABusyEndpointIsAOneLineErrorNamingIt) {
  auto op = make();
  try {
    StreamOperator second(settings);
    FAIL() << "bound twice";
  } catch (const robot::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("stream.endpoint 'ipc://"), std::string::npos) << e.what();
  }
}

TEST_F(StreamOperatorTest, ALeftoverIpcFileOfADeadProcessIsReplaced) {
  std::FILE* f = std::fopen(dir.file("s.sock").c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  auto op = make();
  Client c(op->endpoint());
  c.send(twist(1, 100.0));
  EXPECT_EQ(op->command(at_step(0), 1.0 / 45).kind, loop::Command::Kind::kTwist);
}

TEST_F(StreamOperatorTest, ATcpWildcardPortIsResolved) {
  settings.endpoint = "tcp://127.0.0.1:*";
  auto op = make();
  EXPECT_EQ(op->endpoint().rfind("tcp://127.0.0.1:", 0), 0u);
  EXPECT_EQ(op->endpoint().find('*'), std::string::npos) << op->endpoint();
}

TEST_F(StreamOperatorTest, AnEndpointIsCheckedWithoutKeepingIt) {
  EXPECT_NO_THROW(check_endpoint(settings));
  auto op = make();   // free again
  EXPECT_THROW(check_endpoint(settings), robot::ConfigError);
}

TEST(StreamTiming, OnTheRealArmAStepMayNotWaitPastTheWatchdog) {
  StreamSettings s;
  s.timeout_s = 0.5;
  EXPECT_NO_THROW(check_timing(s, false, 1.0 / 45, 0.05)) << "in simulation the clock waits too";
  try {
    check_timing(s, true, 1.0 / 45, 0.05);
    FAIL() << "0.5 s accepted";
  } catch (const robot::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("stream.timeout_s: 0.5 s would hold the real arm"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("less than 0.0278 s"), std::string::npos) << e.what();
  }
  s.timeout_s = 0.02;
  EXPECT_NO_THROW(check_timing(s, true, 1.0 / 45, 0.05));
}

TEST(StreamSettings, ReadsAndChecksItsSection) {
  const StreamSettings s = parse_stream_settings({{"endpoint", "tcp://127.0.0.1:5555"}, {"timeout_s", 0.2}}, "cfg.json stream");
  EXPECT_EQ(s.endpoint, "tcp://127.0.0.1:5555");
  EXPECT_DOUBLE_EQ(s.timeout_s, 0.2);
  EXPECT_DOUBLE_EQ(s.max_age_s, StreamSettings{}.max_age_s);
  auto message = [](const nlohmann::json& j) {
    try {
      parse_stream_settings(j, "cfg.json stream");
    } catch (const robot::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({{"timeout_s", 0}}), "cfg.json stream: timeout_s: must be a finite positive number of seconds");
  EXPECT_NE(message({{"max_age", 1}}).find("did you mean 'max_age_s'"), std::string::npos);
  EXPECT_NE(message({{"endpoint", "udp://x"}}).find("neither ipc://PATH nor tcp://HOST:PORT"), std::string::npos);
  EXPECT_EQ(message({{"max_age_s", 0}}), "") << "0 turns the age check off";
}

}  // namespace
}  // namespace semsafe::stream
