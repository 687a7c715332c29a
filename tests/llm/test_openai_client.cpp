// The OpenAI-compatible client over real HTTP against a local fake server: answers, headers and
// body, every fault (server down, timeout, 429/503 with Retry-After, 500, 400, truncated and
// malformed bodies, empty choices), concurrency, and the API key's confinement.
#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <set>
#include <nlohmann/json.hpp>

#include "http_test_util.h"
#include "llm_test_util.h"

namespace semsafe::llm {
namespace {

using nlohmann::json;
using testing::FakeOpenAiServer;
using testing::FakeReply;
using testing::FakeRequest;

CompletionRequest simple_request(const std::string& text = "hello") {
  CompletionRequest r;
  r.messages = {{"system", "sys"}, {"user", text}};
  r.seed = 42;
  r.tag = "test request";
  return r;
}

FakeOpenAiServer always(FakeReply reply) {
  return FakeOpenAiServer([reply](const FakeRequest&) { return reply; });
}

TEST(OpenAiClient, ReturnsTheScriptedAnswer) {
  FakeOpenAiServer server([](const FakeRequest&) { return testing::chat_reply("{\"x\":1}"); });
  OpenAiClient client(test::local_config(server.base_url()));
  const auto results = client.complete({simple_request()});
  ASSERT_EQ(results.size(), 1u);
  ASSERT_TRUE(results[0].ok) << results[0].error;
  EXPECT_EQ(results[0].content, "{\"x\":1}");
  EXPECT_EQ(results[0].attempts, 1);
  EXPECT_EQ(server.request_count(), 1);
}

TEST(OpenAiClient, SendsModelMessagesSamplingSeedAndJsonMode) {
  FakeOpenAiServer server([](const FakeRequest&) { return testing::chat_reply("ok"); });
  OpenAiClient client(test::local_config(server.base_url()));
  CompletionRequest r = simple_request("the question");
  r.sampling.temperature = 0.9;
  r.sampling.max_tokens = 123;
  (void)client.complete({r});
  ASSERT_EQ(server.received().size(), 1u);
  const json body = server.received()[0].body;
  EXPECT_EQ(body["model"], "fake-model");
  EXPECT_EQ(body["messages"][1]["content"], "the question");
  EXPECT_DOUBLE_EQ(body["temperature"].get<double>(), 0.9);
  EXPECT_EQ(body["max_tokens"], 123);
  EXPECT_EQ(body["seed"], 42);
  EXPECT_EQ(body["response_format"]["type"], "json_object");
}

TEST(OpenAiClient, SendsTheApiKeyFromTheEnvironmentInTheAuthorizationHeader) {
  test::ScopedEnv env("SEMSAFE_TEST_LLM_KEY", test::kFakeApiKey);
  FakeOpenAiServer server([](const FakeRequest&) { return testing::chat_reply("ok"); });
  OpenAiConfig c = test::local_config(server.base_url());
  c.api_key_env = "SEMSAFE_TEST_LLM_KEY";
  OpenAiClient client(c);
  EXPECT_TRUE(client.has_api_key());
  (void)client.complete({simple_request()});
  EXPECT_EQ(server.received().at(0).authorization, "Bearer " + test::kFakeApiKey);
  EXPECT_EQ(server.received().at(0).raw_body.find(test::kFakeApiKey), std::string::npos);
}

TEST(OpenAiClient, SendsNoAuthorizationWhenTheVariableIsUnset) {
  FakeOpenAiServer server([](const FakeRequest&) { return testing::chat_reply("ok"); });
  OpenAiClient client(test::local_config(server.base_url()));
  EXPECT_FALSE(client.has_api_key());
  (void)client.complete({simple_request()});
  EXPECT_EQ(server.received().at(0).authorization, "");
}

TEST(OpenAiClient, ServerDownFailsAfterBoundedRetries) {
  OpenAiClient client(test::local_config(test::port_url(testing::closed_port())));
  const auto r = client.complete({simple_request()});
  EXPECT_FALSE(r[0].ok);
  EXPECT_EQ(r[0].attempts, 3);
  EXPECT_NE(r[0].error.find("after 3 attempts"), std::string::npos) << r[0].error;
}

TEST(OpenAiClient, TimeoutFailsAfterBoundedRetries) {
  FakeReply slow = testing::chat_reply("late");
  slow.delay_ms = 2000;
  FakeOpenAiServer server = always(slow);
  OpenAiConfig c = test::local_config(server.base_url());
  c.request_timeout_ms = 100;
  c.max_retries = 1;
  OpenAiClient client(c);
  const auto r = client.complete({simple_request()});
  EXPECT_FALSE(r[0].ok);
  EXPECT_EQ(r[0].attempts, 2);
  EXPECT_NE(r[0].error.find("imeout"), std::string::npos) << r[0].error;
}

TEST(OpenAiClient, RetriesAfter429HonouringRetryAfterSeconds) {
  FakeOpenAiServer server([](const FakeRequest& r) {
    if (r.index > 0) return testing::chat_reply("ok");
    FakeReply busy;
    busy.status = 429;
    busy.body = R"({"error":{"message":"rate limited"}})";
    busy.headers = {{"Retry-After", "1"}};
    return busy;
  });
  OpenAiClient client(test::local_config(server.base_url()));
  const auto r = client.complete({simple_request()});
  ASSERT_TRUE(r[0].ok) << r[0].error;
  EXPECT_EQ(r[0].attempts, 2);
  const auto got = server.received();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_GE(got[1].arrived - got[0].arrived, std::chrono::milliseconds(950));   // not the 5 ms backoff
}

TEST(OpenAiClient, RetriesAfter503HonouringRetryAfterFraction) {
  FakeOpenAiServer server([](const FakeRequest& r) {
    if (r.index > 0) return testing::chat_reply("ok");
    FakeReply down;
    down.status = 503;
    down.headers = {{"Retry-After", "0.3"}};
    return down;
  });
  OpenAiClient client(test::local_config(server.base_url()));
  const auto r = client.complete({simple_request()});
  ASSERT_TRUE(r[0].ok) << r[0].error;
  const auto got = server.received();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_GE(got[1].arrived - got[0].arrived, std::chrono::milliseconds(300));   // a lower bound
}

TEST(OpenAiClient, RetriesAfter500) {
  FakeOpenAiServer server([](const FakeRequest& r) {
    if (r.index > 1) return testing::chat_reply("ok");
    FakeReply e;
    e.status = 500;
    e.body = "internal error";
    return e;
  });
  OpenAiClient client(test::local_config(server.base_url()));
  const auto r = client.complete({simple_request()});
  ASSERT_TRUE(r[0].ok) << r[0].error;
  EXPECT_EQ(r[0].attempts, 3);
}

TEST(OpenAiClient, Persistent500FailsNamingTheStatus) {
  FakeReply e;
  e.status = 500;
  e.body = "internal error";
  FakeOpenAiServer server = always(e);
  OpenAiClient client(test::local_config(server.base_url()));
  const auto r = client.complete({simple_request()});
  EXPECT_FALSE(r[0].ok);
  EXPECT_NE(r[0].error.find("HTTP 500"), std::string::npos) << r[0].error;
  EXPECT_EQ(server.request_count(), 3);
}

TEST(OpenAiClient, DoesNotRetry400) {
  FakeReply bad;
  bad.status = 400;
  bad.body = R"({"error":{"message":"bad request"}})";
  FakeOpenAiServer server = always(bad);
  OpenAiClient client(test::local_config(server.base_url()));
  const auto r = client.complete({simple_request()});
  EXPECT_FALSE(r[0].ok);
  EXPECT_EQ(server.request_count(), 1);
  EXPECT_NE(r[0].error.find("HTTP 400"), std::string::npos) << r[0].error;
  EXPECT_NE(r[0].error.find("not retryable"), std::string::npos) << r[0].error;
}

TEST(OpenAiClient, TruncatedBodyIsRetriedThenFails) {
  FakeReply cut = testing::chat_reply("{\"this answer\":\"is cut off in transit\"}");
  cut.truncate = true;
  FakeOpenAiServer server = always(cut);
  OpenAiClient client(test::local_config(server.base_url()));
  const auto r = client.complete({simple_request()});
  EXPECT_FALSE(r[0].ok);
  EXPECT_EQ(r[0].attempts, 3);
  EXPECT_EQ(server.request_count(), 3);
}

TEST(OpenAiClient, MalformedJsonBodyFails) {
  FakeReply junk;
  junk.body = "{\"choices\": [ {\"message\": ";
  FakeOpenAiServer server = always(junk);
  OpenAiClient client(test::local_config(server.base_url()));
  const auto r = client.complete({simple_request()});
  EXPECT_FALSE(r[0].ok);
  EXPECT_NE(r[0].error.find("not valid JSON"), std::string::npos) << r[0].error;
}

TEST(OpenAiClient, EmptyChoicesFails) {
  FakeReply empty;
  empty.body = R"({"id":"x","choices":[]})";
  FakeOpenAiServer server = always(empty);
  OpenAiClient client(test::local_config(server.base_url()));
  const auto r = client.complete({simple_request()});
  EXPECT_FALSE(r[0].ok);
  EXPECT_NE(r[0].error.find("no choices"), std::string::npos) << r[0].error;
}

TEST(OpenAiClient, ReportsTheFinishReasonSoThatACutOffAnswerIsKnown) {
  FakeOpenAiServer server([](const FakeRequest& r) {
    return testing::chat_reply("{\"held_obj", r.index == 0 ? "length" : "stop");
  });
  OpenAiClient client(test::local_config(server.base_url()));
  const auto cut = client.complete({simple_request()});
  ASSERT_TRUE(cut[0].ok) << cut[0].error;
  EXPECT_EQ(cut[0].finish_reason, "length");
  EXPECT_TRUE(cut[0].truncated());
  EXPECT_EQ(cut[0].attempts, 1);   // not a transport failure: the synthesizer decides what to ask next
  const auto whole = client.complete({simple_request()});
  EXPECT_FALSE(whole[0].truncated());
  const auto none = parse_chat_response(R"({"choices":[{"message":{"content":"x"}}]})");
  ASSERT_TRUE(none.ok);
  EXPECT_EQ(none.finish_reason, "");
  const auto empty_cut = parse_chat_response(R"({"choices":[{"message":{"content":null},"finish_reason":"length"}]})");
  ASSERT_TRUE(empty_cut.ok) << empty_cut.error;
  EXPECT_EQ(empty_cut.content, "");
  const auto empty_stop = parse_chat_response(R"({"choices":[{"message":{"content":null},"finish_reason":"stop"}]})");
  EXPECT_FALSE(empty_stop.ok);
  EXPECT_EQ(empty_stop.error, "first choice has no message content (finish_reason \"stop\")");
}

TEST(OpenAiClient, RetryAfterIsALowerBoundWithSeededJitterOnTop) {
  OpenAiConfig c = test::local_config("http://127.0.0.1:1/v1");
  c.backoff_initial_ms = 100;
  c.backoff_max_ms = 400;
  std::mt19937_64 rng(7), same(7);
  std::set<long> spread;
  for (int i = 0; i < 50; ++i) {
    const long d = retry_delay_ms(c, 1, 1000L, rng);
    EXPECT_GE(d, 1000 + 50);    // never before the server's time; at least half the backoff on top
    EXPECT_LE(d, 1000 + 100);
    EXPECT_EQ(d, retry_delay_ms(c, 1, 1000L, same));   // the same seed, the same waits
    spread.insert(d);
  }
  EXPECT_GT(spread.size(), 10u);   // 16 waiting workers do not come back in one burst
  const long capped = retry_delay_ms(c, 3, 10'000'000L, rng);   // capped at retry_after_max_ms
  EXPECT_GE(capped, c.retry_after_max_ms + 200);
  EXPECT_LE(capped, c.retry_after_max_ms + 400);
  const long plain = retry_delay_ms(c, 2, std::nullopt, rng);
  EXPECT_GE(plain, 100);
  EXPECT_LE(plain, 200);
}

TEST(OpenAiClient, ParsesResponsesAndRetryAfterForms) {
  EXPECT_TRUE(parse_chat_response(R"({"choices":[{"message":{"content":"a"}}]})").ok);
  EXPECT_FALSE(parse_chat_response(R"({"choices":[{"message":{"content":null}}]})").ok);
  EXPECT_FALSE(parse_chat_response(R"({"error":{"message":"quota"}})").ok);
  EXPECT_EQ(parse_retry_after_ms("2", 0), 2000);
  EXPECT_EQ(parse_retry_after_ms(" 0.25 ", 0), 250);
  EXPECT_EQ(parse_retry_after_ms("Thu, 01 Jan 1970 00:00:10 GMT", 4), 6000);
  EXPECT_FALSE(parse_retry_after_ms("soon", 0).has_value());
  EXPECT_FALSE(parse_retry_after_ms("-1", 0).has_value());
  EXPECT_TRUE(is_retryable_status(429));
  EXPECT_TRUE(is_retryable_status(503));
  EXPECT_FALSE(is_retryable_status(400));
  EXPECT_FALSE(is_retryable_status(401));
}

TEST(OpenAiClient, KeepsManyRequestsInFlightUpToTheConcurrencyLimit) {
  FakeReply slow = testing::chat_reply("ok");
  slow.delay_ms = 150;
  FakeOpenAiServer server = always(slow);
  OpenAiConfig c = test::local_config(server.base_url());
  c.concurrency = 8;
  OpenAiClient client(c);
  std::vector<CompletionRequest> batch(24, simple_request());
  const auto results = client.complete(batch);
  for (const auto& r : results) EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(server.request_count(), 24);
  EXPECT_GE(server.max_in_flight(), 4) << "requests did not overlap";
  EXPECT_LE(server.max_in_flight(), 8) << "concurrency limit exceeded";
  EXPECT_EQ(client.stats().max_in_flight, 8);
}

TEST(OpenAiClient, NeverLogsOrReturnsTheApiKeyEvenWhenTheServerEchoesIt) {
  test::ScopedEnv env("SEMSAFE_TEST_LLM_KEY", test::kFakeApiKey);
  FakeOpenAiServer server([](const FakeRequest& r) {
    FakeReply echo;
    echo.status = r.index == 0 ? 401 : 500;
    echo.body = "{\"error\":\"bad credentials: " + r.authorization + "\"}";
    return echo;
  });
  test::LogCapture logs;
  OpenAiConfig c = test::local_config(server.base_url());
  c.api_key_env = "SEMSAFE_TEST_LLM_KEY";
  c.max_retries = 0;
  OpenAiClient client(c);
  const auto r = client.complete({simple_request(), simple_request()});
  ASSERT_FALSE(r[0].ok);
  ASSERT_FALSE(r[1].ok);
  // Either request may arrive first (and get the 401): the two travel concurrently.
  EXPECT_NE((r[0].error + r[1].error).find("HTTP 401"), std::string::npos) << r[0].error << " / " << r[1].error;
  for (const auto& res : r) EXPECT_EQ(res.error.find(test::kFakeApiKey), std::string::npos) << res.error;
  EXPECT_FALSE(logs.text().empty());
  EXPECT_EQ(logs.text().find(test::kFakeApiKey), std::string::npos) << logs.text();
}

TEST(OpenAiClient, RejectsUnusableConfiguration) {
  OpenAiConfig c = test::local_config("localhost:8080");
  EXPECT_THROW(OpenAiClient{c}, ConfigError);
  c = test::local_config("http://127.0.0.1:1/v1");
  c.concurrency = 0;
  EXPECT_THROW(OpenAiClient{c}, ConfigError);
}

}  // namespace
}  // namespace semsafe::llm
