// Render throughput of the headless OSMesa renderer: one iteration = one RGB + metric depth +
// instance segmentation frame of a tabletop scene from a moving orbit camera.
#include <benchmark/benchmark.h>

#include "render/camera_trajectory.h"
#include "render/dataset.h"
#include "render/renderer.h"

namespace {

using namespace semsafe;

void render_frames(benchmark::State& state, const char* scene_name, bool noise) {
  const int width = static_cast<int>(state.range(0)), height = static_cast<int>(state.range(1));
  const auto scene = sim::load_scene(scene_name);
  const auto sim = sim::SimModel::build(scene, sim::load_held_object("cup of water"));
  mjData* data = mj_makeData(sim->model());
  mj_resetDataKeyframe(sim->model(), data, sim->keyframe("ready"));
  mj_forward(sim->model(), data);
  render::Renderer renderer(*sim, width, height);
  const auto views = render::orbit_trajectory(scene.scan, 60);
  render::RgbdFrame frame;
  size_t i = 0;
  for (auto _ : state) {
    renderer.render(data, views[i++ % views.size()], frame);
    if (noise) render::apply_depth_noise(frame.depth_m, render::DepthNoiseSettings{}, i);
    benchmark::DoNotOptimize(frame.depth_m.data);
  }
  state.SetItemsProcessed(state.iterations());   // items/s = frames per second
  mj_deleteData(data);
}

void BM_RenderRgbdSeg(benchmark::State& state) { render_frames(state, "laptop_books", false); }
void BM_RenderRgbdSegWithDepthNoise(benchmark::State& state) { render_frames(state, "laptop_books", true); }
void BM_RenderKitchen(benchmark::State& state) { render_frames(state, "kitchen", false); }

BENCHMARK(BM_RenderRgbdSeg)->Args({640, 480})->Args({320, 240})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderRgbdSegWithDepthNoise)->Args({640, 480})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderKitchen)->Args({640, 480})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
