// Cost of the real-time layer's 1 kHz path: one tick of RealtimeLayer while tracking a 45 Hz
// command (the budget is the 1 ms period minus libfranka's own work), the shaper alone, and the
// lock-free handoffs.
#include <benchmark/benchmark.h>

#include "robot/realtime/realtime_layer.h"

namespace {

using semsafe::robot::Joints;
using namespace semsafe::robot::realtime;

Joints moving(long i) {
  Joints u;
  for (int j = 0; j < 7; ++j) u[j] = 0.5 * ((i / 500 + j) % 2 ? 1.0 : -1.0);
  return u;
}

void BM_LayerTickTracking(benchmark::State& state) {
  RealtimeLayer layer(RealtimeConfig{});
  Joints q = semsafe::fr3::kReady, dq{};
  long i = 0;
  for (auto _ : state) {
    if (i % 22 == 0) layer.publish(moving(i), layer.now_s());
    const Joints& u = layer.tick(q, dq, 1e-3);
    benchmark::DoNotOptimize(u.data());
    dq = u;
    ++i;
    if (i % 4000 == 0) q = semsafe::fr3::kReady;  // stay inside the joint range
    for (int j = 0; j < 7; ++j) q[j] += u[j] * 1e-3;
  }
}
BENCHMARK(BM_LayerTickTracking);

void BM_ShaperStep(benchmark::State& state) {
  VelocityShaper shaper(ShaperLimits::fr3(0.9));
  long i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(shaper.step(moving(i++), semsafe::fr3::kReady).data());
  }
}
BENCHMARK(BM_ShaperStep);

void BM_CommandHandoffWriteRead(benchmark::State& state) {
  TripleBuffer<CertifiedCommand> buffer;
  CertifiedCommand c;
  for (auto _ : state) {
    ++c.seq;
    buffer.write(c);
    benchmark::DoNotOptimize(buffer.read().seq);
  }
}
BENCHMARK(BM_CommandHandoffWriteRead);

}  // namespace

BENCHMARK_MAIN();
