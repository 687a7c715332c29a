// A simulated scan mapped in memory: the frames render::render_dataset would write (depth as its
// 16-bit millimetres, poses as the text of poses.txt), fused and enveloped without any file, giving
// the map that map_dataset gives for the written folder.
#pragma once

#include "perception/pipeline.h"
#include "render/dataset.h"
#include "sim/scene.h"

namespace semsafe::perception {

// What the map's "segmentation" source says for an in-memory scan (save_map metadata).
inline constexpr const char* kSceneScanSegmentation =
    "simulator instance segmentation with the scene's labels (simulation ground truth, scanned in memory)";

// render_dataset(scene, settings, DIR), then RgbdDataset::open(DIR), default_inputs and map_dataset
// with `options`, without DIR. Throws what those throw (RenderError, SceneError, DatasetError, ...).
MapResult map_scene_scan(const sim::SceneDescription& scene, const render::RenderSettings& settings,
                         const PipelineOptions& options = {});

}  // namespace semsafe::perception
