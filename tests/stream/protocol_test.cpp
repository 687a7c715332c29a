// The stream protocol v1 as a specification: what a valid command is, and the rejection reason of
// every way a message can be wrong (src/stream/PROTOCOL.md).
#include "stream/protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/fr3_spec.h"

namespace semsafe::stream {
namespace {

ParseResult parse(const std::string& s) { return parse_request(s); }

void expect_rejected(const std::string& text, Rejection why, const std::string& reason_part) {
  const ParseResult p = parse(text);
  ASSERT_FALSE(p.request) << text;
  EXPECT_EQ(p.rejection, why) << text << " -> " << p.reason;
  EXPECT_NE(p.reason.find(reason_part), std::string::npos) << "reason '" << p.reason << "' lacks '" << reason_part << "'";
  EXPECT_EQ(p.reason.find('\n'), std::string::npos) << "one line";
}

TEST(StreamProtocol, ReadsATwistCommand) {
  const ParseResult p = parse(R"({"v":1,"seq":7,"t_send_s":12.5,"twist":[0.1,-0.2,0.3,0,0,0.5]})");
  ASSERT_TRUE(p.request) << p.reason;
  EXPECT_EQ(p.request->seq, 7u);
  EXPECT_DOUBLE_EQ(p.request->t_send_s, 12.5);
  EXPECT_EQ(p.request->command.kind, loop::Command::Kind::kTwist);
  EXPECT_TRUE(p.request->command.twist.linear.isApprox(Eigen::Vector3d(0.1, -0.2, 0.3)));
  EXPECT_TRUE(p.request->command.twist.angular.isApprox(Eigen::Vector3d(0, 0, 0.5)));
}

TEST(StreamProtocol, ReadsAJointVelocityCommand) {
  const ParseResult p = parse(R"({"v":1,"seq":0,"t_send_s":1,"dq":[0.1,0.2,0.3,0.4,0.5,0.6,-0.7]})");
  ASSERT_TRUE(p.request) << p.reason;
  EXPECT_EQ(p.request->command.kind, loop::Command::Kind::kJointVelocity);
  EXPECT_DOUBLE_EQ(p.request->command.dq[6], -0.7);
}

TEST(StreamProtocol, ReadsAClientStopWithItsReason) {
  const ParseResult p = parse(R"({"v":1,"seq":3,"t_send_s":1,"stop":"task done"})");
  ASSERT_TRUE(p.request) << p.reason;
  EXPECT_EQ(p.request->command.kind, loop::Command::Kind::kStop);
  EXPECT_NE(p.request->command.reason.find("task done"), std::string::npos);
}

TEST(StreamProtocol, RefusesWhatIsNotAJsonObject) {
  expect_rejected("{\"v\":1,", Rejection::kMalformed, "not valid JSON");
  expect_rejected("[1,2,3]", Rejection::kMalformed, "object");
  expect_rejected("", Rejection::kMalformed, "not valid JSON");
  // Python's json.dumps writes NaN, which is not JSON.
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"twist":[NaN,0,0,0,0,0]})", Rejection::kMalformed, "not valid JSON");
  expect_rejected(std::string(kMaxMessageBytes + 1, ' '), Rejection::kMalformed, "longer than");
  expect_rejected(R"({"v":1,"seq":1,"seq":2,"t_send_s":1,"twist":[0,0,0,0,0,0]})", Rejection::kMalformed, "twice");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"twist":[[[0]],0,0,0,0,0]})", Rejection::kMalformed, "nested");
}

TEST(StreamProtocol, RefusesAMissingOrOtherVersion) {
  expect_rejected(R"({"seq":1,"t_send_s":1,"twist":[0,0,0,0,0,0]})", Rejection::kVersion, "'v'");
  expect_rejected(R"({"v":2,"seq":1,"t_send_s":1,"twist":[0,0,0,0,0,0]})", Rejection::kVersion, "got 2");
  expect_rejected(R"({"v":"1","seq":1,"t_send_s":1,"twist":[0,0,0,0,0,0]})", Rejection::kVersion, "must be 1");
}

TEST(StreamProtocol, RefusesMissingExtraOrAmbiguousFields) {
  expect_rejected(R"({"v":1,"t_send_s":1,"twist":[0,0,0,0,0,0]})", Rejection::kFields, "'seq' is missing");
  expect_rejected(R"({"v":1,"seq":1,"twist":[0,0,0,0,0,0]})", Rejection::kFields, "'t_send_s' is missing");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1})", Rejection::kFields, "exactly one");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"twist":[0,0,0,0,0,0],"dq":[0,0,0,0,0,0,0]})", Rejection::kFields,
                  "exactly one");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"twist":[0,0,0,0,0,0],"speed":2})", Rejection::kFields,
                  "unknown key 'speed'");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"twits":[0,0,0,0,0,0]})", Rejection::kFields, "did you mean 'twist'");
}

TEST(StreamProtocol, RefusesFieldsOfTheWrongTypeOrLength) {
  expect_rejected(R"({"v":1,"seq":1.5,"t_send_s":1,"twist":[0,0,0,0,0,0]})", Rejection::kType, "'seq' must be an integer");
  expect_rejected(R"({"v":1,"seq":"1","t_send_s":1,"twist":[0,0,0,0,0,0]})", Rejection::kType, "'seq'");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":"now","twist":[0,0,0,0,0,0]})", Rejection::kType, "'t_send_s'");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"twist":[0,0,0]})", Rejection::kType, "array of 6");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"dq":[0,0,0,0,0,0]})", Rejection::kType, "array of 7");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"dq":[0,0,0,"x",0,0,0]})", Rejection::kType, "'dq'[3]");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"stop":true})", Rejection::kType, "'stop' must be a string");
}

// JSON has no NaN or infinity, and the parser refuses a number that overflows a double, so a
// non-finite value never gets as far as the field checks (which test std::isfinite all the same).
TEST(StreamProtocol, RefusesNumbersThatOverflowToInfinity) {
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"twist":[1e400,0,0,0,0,0]})", Rejection::kMalformed, "overflow");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":-1e999,"twist":[0,0,0,0,0,0]})", Rejection::kMalformed, "overflow");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"dq":[0,0,Infinity,0,0,0,0]})", Rejection::kMalformed, "not valid JSON");
}

TEST(StreamProtocol, RefusesValuesBeyondTheFr3AndTheTwistBounds) {
  expect_rejected(R"({"v":1,"seq":-1,"t_send_s":1,"twist":[0,0,0,0,0,0]})", Rejection::kOutOfRange, "negative");
  // Joint 5's limit is 5.26 rad/s, joint 1's 2.62.
  EXPECT_TRUE(parse(R"({"v":1,"seq":1,"t_send_s":1,"dq":[0,0,0,0,5.2,0,0]})").request);
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"dq":[2.63,0,0,0,0,0,0]})", Rejection::kOutOfRange, "'dq'[0]");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"dq":[0,0,0,0,0,0,-5.3]})", Rejection::kOutOfRange, "'dq'[6]");
  EXPECT_TRUE(parse(R"({"v":1,"seq":1,"t_send_s":1,"twist":[2,2,0,1.5,1.5,0]})").request);
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"twist":[2,2.3,0,0,0,0]})", Rejection::kOutOfRange, "linear speed");
  expect_rejected(R"({"v":1,"seq":1,"t_send_s":1,"twist":[0,0,0,2,0,1.6]})", Rejection::kOutOfRange, "angular speed");
}

TEST(StreamProtocol, KeepsTheSeqOfARefusedMessageWhenItCanBeRead) {
  EXPECT_EQ(parse(R"({"v":1,"seq":9,"t_send_s":1,"twist":[0,0]})").seq, std::optional<std::uint64_t>(9));
  EXPECT_FALSE(parse("nonsense").seq);
}

TEST(StreamProtocol, OrderMustIncreaseStrictly) {
  Request r;
  r.seq = 5;
  r.t_send_s = 10.0;
  EXPECT_FALSE(check_order_and_age(r, std::nullopt, 10.0, 0.1, 0.01));
  EXPECT_FALSE(check_order_and_age(r, 4u, 10.0, 0.1, 0.01));
  const auto repeated = check_order_and_age(r, 5u, 10.0, 0.1, 0.01);
  ASSERT_TRUE(repeated);
  EXPECT_EQ(repeated->rejection, Rejection::kSequence);
  EXPECT_NE(repeated->reason.find("repeated"), std::string::npos);
  const auto older = check_order_and_age(r, 8u, 10.0, 0.1, 0.01);
  ASSERT_TRUE(older);
  EXPECT_NE(older->reason.find("out of order"), std::string::npos);
}

TEST(StreamProtocol, AgeIsTheReceiversClockMinusTheSendersStamp) {
  Request r;
  r.seq = 1;
  r.t_send_s = 100.0;
  EXPECT_FALSE(check_order_and_age(r, std::nullopt, 100.09, 0.1, 0.01));
  const auto stale = check_order_and_age(r, std::nullopt, 100.2, 0.1, 0.01);
  ASSERT_TRUE(stale);
  EXPECT_EQ(stale->rejection, Rejection::kStale);
  EXPECT_NE(stale->reason.find("0.2 s old"), std::string::npos) << stale->reason;
  const auto future = check_order_and_age(r, std::nullopt, 99.0, 0.1, 0.01);
  ASSERT_TRUE(future);
  EXPECT_EQ(future->rejection, Rejection::kStale);
  EXPECT_NE(future->reason.find("future"), std::string::npos);
  // max_age_s <= 0: a sender whose clock is not comparable; only the future check stays.
  EXPECT_FALSE(check_order_and_age(r, std::nullopt, 1e6, 0.0, 0.01));
}

TEST(StreamProtocol, SmallestHPerKindFromGroupNames) {
  const std::vector<std::string> names = {"h_sem_laptop_above", "h_sem_laptop_around", "h_env_table", "h_self_link7_link0",
                                          "h_lim_q1", "h_lim_q2"};
  const double inf = std::numeric_limits<double>::infinity();
  const KindMinima m = kind_minima(names, {0.3, 0.1, inf, 0.05, 0.2, std::nan("")});
  EXPECT_DOUBLE_EQ(m.sem, 0.1);
  EXPECT_EQ(m.env, inf);
  EXPECT_DOUBLE_EQ(m.self, 0.05);
  EXPECT_EQ(m.lim, -inf) << "a NaN h counts as violated";
}

TEST(StreamProtocol, RepliesCarryStepStatusAndHPerKind) {
  loop::StepRecord rec;
  rec.obs.step = 12;
  rec.command_kind = loop::Command::Kind::kTwist;
  rec.status = loop::StepStatus::kRelaxed;
  rec.enforced = true;
  filter::FilterResult fr;
  fr.reason = "semantic rows relaxed";
  rec.filter_result = &fr;
  rec.u_sent[2] = 0.25;
  const double inf = std::numeric_limits<double>::infinity();
  const nlohmann::json j = accepted_reply(4, rec, KindMinima{0.1, inf, 0.2, -inf}, 0.003);
  EXPECT_EQ(j["v"], 1);
  EXPECT_EQ(j["seq"], 4);
  EXPECT_EQ(j["step"], 12);
  EXPECT_EQ(j["accepted"], true);
  EXPECT_EQ(j["status"], "relaxed");
  EXPECT_EQ(j["enforced"], true);
  EXPECT_EQ(j["filter_reason"], "semantic rows relaxed");
  EXPECT_EQ(j["command"], "twist");
  EXPECT_DOUBLE_EQ(j["u_sent"][2].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["h_min"]["sem"].get<double>(), 0.1);
  EXPECT_TRUE(j["h_min"]["env"].is_null());
  EXPECT_EQ(j["h_min"]["lim"], "nan");
  const nlohmann::json r = rejected_reply(std::nullopt, 3, Rejection::kNonFinite, "'dq'[2] is not finite");
  EXPECT_EQ(r["accepted"], false);
  EXPECT_TRUE(r["seq"].is_null());
  EXPECT_EQ(r["step"], 3);
  EXPECT_EQ(r["error"], "non_finite");
}

}  // namespace
}  // namespace semsafe::stream
