#include "perception/pipeline.h"

#include <filesystem>

namespace semsafe::perception {

DatasetInputs default_inputs(const RgbdDataset& dataset) {
  DatasetInputs in;
  if (std::filesystem::is_directory(std::filesystem::path(dataset.dir()) / "masks")) {
    in.segmenter = std::make_unique<MaskFileSegmenter>(dataset.dir());
    in.labeller = std::make_unique<MaskFileLabeller>(dataset.dir());
    in.description = "masks/ folder (external segmenter masks and labels)";
    return in;
  }
  if (dataset.has_seg() && dataset.has_objects()) {
    in.segmenter = std::make_unique<InstanceSegmenter>();
    in.labeller = std::make_unique<GroundTruthLabeller>(dataset.objects());
    in.description = "seg/ images with objects.json labels (simulation ground truth)";
    return in;
  }
  throw DatasetError(dataset.dir() + ": no segmentation: needs a masks/ folder, or seg/ images with objects.json");
}

MapResult map_frames(int num_frames, const FrameLoader& load, const CameraIntrinsics& intrinsics,
                     const Segmenter& segmenter, const Labeller& labeller, const PipelineOptions& options,
                     const std::string& source) {
  MapBuilder builder(options.mapper);
  int skipped = 0;
  RgbdFrame frame;
  for (int i = 0; i < num_frames; ++i) {
    try {
      load(i, frame);
      builder.add_frame(frame, intrinsics, segmenter, labeller);
    } catch (const std::exception& e) {
      if (!options.skip_bad_frames) throw;
      builder.add_warning(std::string("frame skipped: ") + e.what());
      ++skipped;
    }
    if (options.progress) options.progress->done("frame " + std::to_string(i));
  }
  if (skipped == num_frames)
    throw DatasetError(source + ": every frame was unusable (" + std::to_string(skipped) + " skipped)");
  MapResult map = builder.finish();
  fit_map_envelopes(map, options.envelopes);
  return map;
}

MapResult map_dataset(const RgbdDataset& dataset, const Segmenter& segmenter, const Labeller& labeller,
                      const PipelineOptions& options) {
  RgbdDataset::FrameBuffers buffers;
  const FrameLoader load = [&](int i, RgbdFrame& frame) { dataset.load_frame(i, frame, buffers); };
  return map_frames(dataset.num_frames(), load, dataset.intrinsics(), segmenter, labeller, options, dataset.dir());
}

MapResult map_dataset(const RgbdDataset& dataset, const PipelineOptions& options) {
  const DatasetInputs in = default_inputs(dataset);
  return map_dataset(dataset, *in.segmenter, *in.labeller, options);
}

}  // namespace semsafe::perception
