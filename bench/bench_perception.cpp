// Perception speed: the scan is rendered once (laptop_books, 100 frames, 640x480, depth and pose
// noise) into a temporary dataset; the benchmarks then time the map building and the envelopes.
//   BM_FuseDecodedFrames   100 frames already in memory -> object map (frames/s as a counter)
//   BM_FuseFromFiles       the same including PNG decoding and validation of every frame
//   BM_FitObjectEnvelope   part split + Ceres fits + conservative growth, per object of the map
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <unistd.h>

#include "perception/map_envelopes.h"
#include "perception/pipeline.h"
#include "render/dataset.h"
#include "sim/scene.h"

namespace {

using namespace semsafe;
namespace fs = std::filesystem;

constexpr int kFrames = 100;

struct Fixture {
  std::string dir;
  std::unique_ptr<perception::RgbdDataset> dataset;
  std::vector<perception::RgbdFrame> frames;
  perception::MapResult map;   // fused once, for the envelope benchmark

  Fixture() {
    dir = (fs::temp_directory_path() / ("semsafe_bench_perception_" + std::to_string(::getpid()))).string();
    render::RenderSettings s;
    s.frames = kFrames;
    s.depth_noise = true;
    s.pose_noise_m = 0.003;
    s.pose_noise_deg = 0.2;
    s.seed = 1;
    render::render_dataset(sim::load_scene("laptop_books", 1), s, dir);
    dataset = std::make_unique<perception::RgbdDataset>(perception::RgbdDataset::open(dir));
    for (int i = 0; i < dataset->num_frames(); ++i) frames.push_back(dataset->load_frame(i));
    map = fuse();
  }
  ~Fixture() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  perception::MapResult fuse() const {
    const auto in = perception::default_inputs(*dataset);
    perception::MapBuilder builder;
    for (const auto& f : frames) builder.add_frame(f, dataset->intrinsics(), *in.segmenter, *in.labeller);
    return builder.finish();
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_FuseDecodedFrames(benchmark::State& state) {
  Fixture& fx = fixture();
  size_t objects = 0;
  for (auto _ : state) {
    const perception::MapResult map = fx.fuse();
    objects = map.objects.size();
    benchmark::DoNotOptimize(objects);
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(kFrames) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["objects"] = static_cast<double>(objects);
}
BENCHMARK(BM_FuseDecodedFrames)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

void BM_FuseFromFiles(benchmark::State& state) {
  Fixture& fx = fixture();
  const auto in = perception::default_inputs(*fx.dataset);
  // As map_dataset reads them: one frame and one set of decoding buffers reused for every frame.
  perception::RgbdFrame frame;
  perception::RgbdDataset::FrameBuffers buffers;
  for (auto _ : state) {
    perception::MapBuilder builder;
    for (int i = 0; i < fx.dataset->num_frames(); ++i) {
      fx.dataset->load_frame(i, frame, buffers);
      builder.add_frame(frame, fx.dataset->intrinsics(), *in.segmenter, *in.labeller);
    }
    benchmark::DoNotOptimize(builder.finish());
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(kFrames) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FuseFromFiles)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

void BM_FitObjectEnvelope(benchmark::State& state) {
  Fixture& fx = fixture();
  const auto& object = fx.map.objects.at(static_cast<size_t>(state.range(0)));
  perception::PointList pts;
  for (const auto& p : object.cloud) pts.push_back(p.cast<double>());
  size_t parts = 0;
  for (auto _ : state) {
    const perception::ObjectEnvelope env = perception::fit_object_envelope(pts, 0.02);
    parts = env.parts.size();
    benchmark::DoNotOptimize(parts);
  }
  state.SetLabel(object.label);
  state.counters["points"] = static_cast<double>(pts.size());
  state.counters["parts"] = static_cast<double>(parts);
}
BENCHMARK(BM_FitObjectEnvelope)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
