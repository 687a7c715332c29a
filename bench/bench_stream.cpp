// Round trip of the stream operator (issue 15 item 5): a REQ client sends a twist at a fixed pace
// (45 Hz, the control rate, and 1 kHz) and times until the reply with the certified command is
// read. Two servers in a thread:
// - BM_StreamEpisode: the episode `semsafe run --operator stream` runs (the episode world of
//   laptop_books with a cup of water, the semantic filter, the MuJoCo backend) driven by
//   loop::ControlLoop; the reply leaves before the backend's tick, so physics is in the figure only
//   when a command arrives while the previous step is still simulating (1 kHz: every time).
// - BM_StreamFilter: the control step alone (StreamOperator -> diff IK -> the filter -> reply),
//   the arm integrated kinematically: the stream's and the filter's share.
// Counters: rtt_p50_us, rtt_p99_us, rtt_max_us over the certified replies, filter_p50_us (episode:
// certify() alone), achieved_hz (commands per second answered), stale (commands refused for their
// age, max_age_s 0.1 s: the machine was busy); the time column is the mean round trip.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "bench/runner/episode_world.h"
#include "envelopes/bounding_fitter.h"
#include "envelopes/build_envelopes.h"
#include "filter/diff_ik.h"
#include "filter/safety_filter.h"
#include "filter/semantic_adapter.h"
#include "sim/held_object.h"
#include "sim/scene.h"
#include "stream/stream_operator.h"
#include "support/test_data.h"

namespace {

using namespace semsafe;

std::unique_ptr<filter::SafetyFilter> laptop_books_filter(const filter::FilterSettings& settings) {
  const sim::SceneDescription scene = sim::load_scene("laptop_books");
  std::vector<envelopes::ObjectPoints> objects;
  for (const sim::SceneObject& o : scene.objects) {
    envelopes::ObjectPoints p{o.name, o.label, o.is_support, {}};
    for (const sim::Primitive& part : o.parts) p.parts.push_back(part.sample_surface(0.01));
    objects.push_back(std::move(p));
  }
  std::vector<filter::HeldPartBox> boxes;
  for (const sim::Primitive& part : sim::load_held_object("cup of water").parts) {
    Eigen::Vector3d lo, hi;
    part.bounding_box(lo, hi);
    boxes.push_back({0.5 * (lo + hi), 0.5 * (hi - lo), Eigen::Matrix3d::Identity()});
  }
  context::SemanticContext c;
  c.held = "cup of water";
  c.unsafe_relations = {{"laptop", context::SpatialRelation::kAbove}, {"laptop", context::SpatialRelation::kAround}};
  c.caution = {{"laptop", true}};
  c.rotation = context::Rotation::kConstrained;
  const envelopes::Envelopes env = envelopes::build_envelopes(
      objects, c, {scene.workspace.min, scene.workspace.max}, envelopes::BoundingSuperquadricFitter());
  return std::make_unique<filter::SafetyFilter>(
      settings, filter::make_filter_scene(env, c, settings, filter::make_held_object("cup of water", boxes)));
}

// The control steps' side: serves until the client's stop command.
void serve(stream::StreamOperator& op, filter::SafetyFilter& filter, double dt_s) {
  filter::DiffIk ik;
  filter::FilterResult result = filter.make_result();
  loop::Observation obs;
  obs.q = Eigen::Map<const filter::Vector7d>(fr3::kReady.data());
  filter.capture_desired_rotation(obs.q);
  for (;; ++obs.step) {
    const loop::Command cmd = op.command(obs, dt_s);
    if (cmd.kind == loop::Command::Kind::kStop && cmd.reason.find("bench done") != std::string::npos) return;
    loop::StepRecord rec;
    rec.obs = obs;
    rec.command_kind = cmd.kind;
    if (cmd.kind == loop::Command::Kind::kTwist) {
      filter::Vector6d twist;
      twist << cmd.twist.linear, cmd.twist.angular;
      rec.u_cmd = ik.solve(obs.q, twist);
    }
    filter.certify(obs.q, rec.u_cmd, result);
    rec.u_sent = result.u_cert;
    rec.status = result.status == filter::FilterStatus::kCertified ? loop::StepStatus::kCertified
                 : result.status == filter::FilterStatus::kRelaxed ? loop::StepStatus::kRelaxed
                                                                    : loop::StepStatus::kSafeStop;
    rec.filter_result = &result;
    op.outcome(rec);
    obs.q += result.u_cert * dt_s;
    obs.t_s += dt_s;
  }
}

stream::StreamSettings bench_stream_settings() {
  stream::StreamSettings ss;
  ss.endpoint = "ipc:///tmp/semsafe-bench-stream-" + std::to_string(::getpid()) + ".sock";
  ss.timeout_s = 2.0;
  return ss;
}

// The client: paced twists, each timed to its reply; then a stop that ends the server.
void drive(benchmark::State& state, const std::string& endpoint, const stream::StreamStats& stats) {
  const double rate_hz = static_cast<double>(state.range(0));
  zmq::context_t context{1};
  zmq::socket_t req{context, zmq::socket_type::req};
  req.set(zmq::sockopt::linger, 0);
  req.set(zmq::sockopt::rcvtimeo, 5000);
  req.connect(endpoint);
  std::vector<double> rtt_us;
  std::uint64_t seq = 0;
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  const auto start = std::chrono::steady_clock::now();
  auto next = start;
  char text[256];
  for (auto _ : state) {
    std::this_thread::sleep_until(next);
    next += period;
    // A slow circle at the laptop's height: the filter has work to do.
    const double t = static_cast<double>(seq) / rate_hz;
    const int n = std::snprintf(text, sizeof text, R"({"v":1,"seq":%llu,"t_send_s":%.9f,"twist":[%.4f,%.4f,0,0,0,0.2]})",
                                static_cast<unsigned long long>(++seq), stream::StreamOperator::monotonic_s(),
                                0.15 * std::cos(t), 0.15 * std::sin(t));
    const auto t0 = std::chrono::steady_clock::now();
    req.send(zmq::buffer(text, static_cast<std::size_t>(n)), zmq::send_flags::none);
    zmq::message_t reply;
    if (!req.recv(reply)) {
      state.SkipWithError("no reply within 5 s");
      break;
    }
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(us * 1e-6);
    // A stale refusal (the step read the command more than max_age_s after it was sent: the
    // machine was busy) is counted, not timed: it carries no certified command.
    if (reply.to_string_view().find("\"accepted\":true") != std::string_view::npos) {
      rtt_us.push_back(us);
    } else if (reply.to_string_view().find("\"error\":\"stale\"") == std::string_view::npos) {
      state.SkipWithError(("refused: " + reply.to_string()).c_str());
      break;
    }
  }
  const int n = std::snprintf(text, sizeof text, R"({"v":1,"seq":%llu,"t_send_s":%.9f,"stop":"bench done"})",
                              static_cast<unsigned long long>(++seq), stream::StreamOperator::monotonic_s());
  req.send(zmq::buffer(text, static_cast<std::size_t>(n)), zmq::send_flags::none);
  if (rtt_us.empty()) return;
  std::sort(rtt_us.begin(), rtt_us.end());
  auto at = [&](double p) { return rtt_us[std::min(rtt_us.size() - 1, static_cast<std::size_t>(p * static_cast<double>(rtt_us.size())))]; };
  state.counters["rtt_p50_us"] = at(0.5);
  state.counters["rtt_p99_us"] = at(0.99);
  state.counters["rtt_max_us"] = rtt_us.back();
  // Below the pacing rate when the server cannot keep up (each round trip then waits for the step before).
  state.counters["achieved_hz"] =
      static_cast<double>(rtt_us.size()) / std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  state.counters["stale"] = stats.stale;
  state.counters["rejected"] = stats.rejected;
}

void BM_StreamFilter(benchmark::State& state) {
  filter::FilterSettings settings;
  auto filter = laptop_books_filter(settings);
  stream::StreamOperator op(bench_stream_settings());
  op.set_group_names({}, filter->group_names());
  std::thread server([&] { serve(op, *filter, settings.dt_s); });
  drive(state, op.endpoint(), op.stats());
  server.join();
}

void BM_StreamEpisode(benchmark::State& state) {
  test::TempDir dir;
  runner::EpisodeConfig config;   // laptop_books, a cup of water, the semantic filter, MuJoCo
  const auto world = runner::build_episode_world(config, dir.path());
  stream::StreamOperator op(bench_stream_settings());
  op.set_group_names(world->semantic->group_names(), world->semantic->group_names());
  loop::ControlLoop control(world->loop_parts(config), runner::loop_settings(config));
  std::vector<double> filter_us;
  std::thread server([&] {
    while (op.stats().client_stops == 0) {
      const loop::StepRecord& r = control.step(op);
      if (r.filter_result) filter_us.push_back(r.filter_result->step_us);
    }
  });
  drive(state, op.endpoint(), op.stats());
  server.join();
  // The filter's share of the round trip (certify() alone, the same steps).
  std::sort(filter_us.begin(), filter_us.end());
  if (!filter_us.empty()) state.counters["filter_p50_us"] = filter_us[filter_us.size() / 2];
}

// 10 s at the control rate, 5 s at 1 kHz.
BENCHMARK(BM_StreamEpisode)->Arg(45)->Iterations(450)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StreamEpisode)->Arg(1000)->Iterations(5000)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StreamFilter)->Arg(45)->Iterations(450)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StreamFilter)->Arg(1000)->Iterations(5000)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
