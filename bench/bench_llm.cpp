// Benchmarks of semantic constraint synthesis: the offline reasoner on the paper's cluttered
// 17-object scene (target: under 10 ms), and the OpenAI-compatible client against a local fake
// server with an artificial per-request model latency: wall time of a multi-prompt run with k = 5,
// requests in flight, and client overhead per request.
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "llm/synth/offline_reasoner.h"
#include "llm/synth/openai_client.h"
#include "llm/synth/synthesizer.h"
#include "llm/synth/testing/fake_openai_server.h"

namespace semsafe::llm {
namespace {

// Plausible labels of the paper's cluttered tabletop scene (17 objects, section V-C).
const std::vector<std::string> kCluttered17 = {
    "table",       "laptop",      "keyboard", "monitor",      "smartphone", "books",
    "paper towel roll", "wine glass", "coffee mug", "potted plant", "power strip", "scissors",
    "apple",       "bowl",        "napkin",   "tennis ball",  "lamp"};

const char* const kHeld[] = {"cup of water", "dry sponge", "lit candle", "mystery device"};

void BM_OfflineSynthesis17Objects(benchmark::State& state) {
  const std::string held = kHeld[state.range(0)];
  OfflineSynthesizer synthesizer;
  SynthesisResult last;
  for (auto _ : state) {
    last = synthesizer.synthesize({held, kCluttered17, ""});
    benchmark::DoNotOptimize(last);
  }
  state.SetLabel(held);
  state.counters["unsafe_relations"] = static_cast<double>(last.context.unsafe_relations.size());
}
BENCHMARK(BM_OfflineSynthesis17Objects)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

// The fake model answers as the offline reasoner would, so the answers are valid and realistic.
testing::Oracle reasoner_oracle() {
  auto reasoner = std::make_shared<OfflineReasoner>(KnowledgeBase::embedded());
  return [reasoner](const std::string& held, const std::string& object, const std::string& what) {
    const KnowledgeBase& kb = KnowledgeBase::embedded();
    const LabelResolution h = kb.resolve(held);
    if (what == "rotation") return reasoner->judge_pose(h);
    const PairJudgement j = reasoner->judge_pair(h, kb.resolve(object));
    if (what == "caution") return j.caution;
    const auto r = context::parse_spatial_relation(what);
    return r && j.unsafe.test(static_cast<std::size_t>(*r));
  };
}

OpenAiConfig bench_config(const testing::FakeOpenAiServer& server, int concurrency) {
  OpenAiConfig c;
  c.base_url = server.base_url();
  c.model = "fake-model";
  c.api_key_env = "SEMSAFE_BENCH_NO_KEY";
  c.concurrency = concurrency;
  c.request_timeout_ms = 30000;
  return c;
}

// Args: model latency (ms), concurrency, scene objects. Multi-prompt, k = 5.
void BM_OpenAiMultiPromptK5(benchmark::State& state) {
  const int latency_ms = static_cast<int>(state.range(0));
  const int concurrency = static_cast<int>(state.range(1));
  const std::vector<std::string> objects(kCluttered17.begin(), kCluttered17.begin() + state.range(2));
  testing::FakeOpenAiServer server(testing::oracle_responder(reasoner_oracle(), latency_ms), concurrency + 16);
  auto client = std::make_shared<OpenAiClient>(bench_config(server, concurrency));
  VotingOptions options;
  options.votes = 5;
  LlmSynthesizer synthesizer(client, options);
  long requests = 0, fallbacks = 0;
  double wall_s = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const SynthesisResult r = synthesizer.synthesize({"cup of water", objects, ""});
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    requests = r.stats.completions;
    fallbacks += r.context.fallback_count();
  }
  wall_s /= double(state.iterations());
  // The latency-bound ideal: full waves of `concurrency` requests, each taking the model latency.
  const double ideal_s = std::ceil(double(requests) / concurrency) * latency_ms / 1000.0;
  state.counters["requests"] = static_cast<double>(requests);
  state.counters["max_in_flight"] = server.max_in_flight();
  state.counters["ideal_ms"] = ideal_s * 1000.0;
  state.counters["fallbacks"] = static_cast<double>(fallbacks);
  // Wall time beyond the ideal, per request: what the client (and the local server) add.
  state.counters["overhead_us_per_req"] = (wall_s - ideal_s) / double(requests) * 1e6;
}
BENCHMARK(BM_OpenAiMultiPromptK5)
    ->Args({50, 16, 3})
    ->Args({50, 16, 17})
    ->Args({50, 64, 17})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

// Client cost per request with no model latency: a batch of 256 small chat requests.
void BM_OpenAiClientPerRequest(benchmark::State& state) {
  const int concurrency = static_cast<int>(state.range(0));
  testing::FakeOpenAiServer server([](const testing::FakeRequest&) { return testing::chat_reply("{\"ok\":true}"); },
                                   concurrency + 16);
  OpenAiClient client(bench_config(server, concurrency));
  std::vector<CompletionRequest> batch(256);
  for (auto& r : batch) r.messages = {{"user", "ping"}};
  for (auto _ : state) benchmark::DoNotOptimize(client.complete(batch));
  state.counters["requests"] = benchmark::Counter(256.0 * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["max_in_flight"] = server.max_in_flight();
}
BENCHMARK(BM_OpenAiClientPerRequest)->Arg(1)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace semsafe::llm

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
