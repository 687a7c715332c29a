#include "perception/scene_scan.h"

#include <stdexcept>

#include "perception/labeller.h"
#include "perception/segmenter.h"

namespace semsafe::perception {

MapResult map_scene_scan(const sim::SceneDescription& scene, const render::RenderSettings& settings,
                         const PipelineOptions& options) {
  render::SceneScan scan(scene, settings);
  const std::string source = "in-memory scan of " + scene.name;
  // The renderer knows its intrinsics once it has drawn a frame.
  render::ScanFrame scanned;
  if (!scan.next(scanned)) throw DatasetError(source + ": no frames");
  // intrinsics.json as render_dataset writes it (JSON keeps doubles exactly), 1000 units per metre.
  const render::Intrinsics& K = scan.intrinsics();
  CameraIntrinsics k;
  k.width = K.width, k.height = K.height;
  k.fx = K.fx, k.fy = K.fy, k.cx = K.cx, k.cy = K.cy;
  k.depth_scale = 1000.0;
  try {
    validate_intrinsics(k, source);
  } catch (const std::invalid_argument& e) {
    throw DatasetError(e.what());
  }
  // objects.json: every scene object in scene order.
  std::vector<DatasetObjectInfo> objects;
  for (const auto& o : scene.objects) objects.push_back({o.instance_id, o.name, o.label});
  const InstanceSegmenter segmenter;
  const GroundTruthLabeller labeller(objects);

  const FrameLoader load = [&](int i, RgbdFrame& frame) {
    if ((i > 0 && !scan.next(scanned)) || scanned.index != i)
      throw std::logic_error(source + ": frame " + std::to_string(i) + " requested out of order");
    frame.index = i;
    // As RgbdDataset::load_frame decodes depth/NNNNNN.png and seg/NNNNNN.png.
    scanned.depth_mm.convertTo(frame.depth_m, CV_32FC1, 1.0 / k.depth_scale);
    scanned.seg.copyTo(frame.seg);
    const auto poses = parse_poses(scanned.pose_line, source + " poses");
    const auto pose = poses.find(i);
    if (pose == poses.end()) throw DatasetError(source + ": no pose for frame " + std::to_string(i));
    frame.T_world_cam = pose->second;
  };
  return map_frames(scan.frames(), load, k, segmenter, labeller, options, source);
}

}  // namespace semsafe::perception
