// Speed of the episode video writer: one iteration = one MP4 of a logged 45-step episode (books,
// cup of water), rebuilding scene and envelopes once and rendering, overlaying and encoding every
// step. items/s = written frames per second.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <string>

#include "bench/runner/episode.h"
#include "bench/runner/episode_video.h"

namespace {

using namespace semsafe;

constexpr int kSteps = 45;

std::string episode_dir() {
  static const std::string dir = [] {
    std::random_device rd;
    const auto d = std::filesystem::temp_directory_path() / ("semsafe-bench-video-" + std::to_string(rd()));
    runner::EpisodeConfig c;
    c.scene = "books";
    c.held = "cup of water";
    c.steps = kSteps;
    runner::run_episode(c, d.string());
    return d.string();
  }();
  return dir;
}

void BM_WriteEpisodeVideo(benchmark::State& state) {
  runner::VideoOptions o;
  o.width = static_cast<int>(state.range(0));
  o.height = static_cast<int>(state.range(1));
  o.draw_envelopes = state.range(2) != 0;
  const std::string dir = episode_dir();
  for (auto _ : state) benchmark::DoNotOptimize(runner::write_episode_video(dir, dir + "/bench.mp4", o).frames);
  state.SetItemsProcessed(state.iterations() * kSteps);
}

BENCHMARK(BM_WriteEpisodeVideo)
    ->Args({960, 720, 1})
    ->Args({640, 480, 1})
    ->Args({640, 480, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  std::filesystem::remove_all(episode_dir());
  return 0;
}
