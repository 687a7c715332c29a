// Instance masks per frame, behind one interface: the simulator's instance-id images now, masks
// written by an external segmenter (e.g. SAM run elsewhere) for real recordings.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "perception/rgbd_frame.h"

namespace semsafe::perception {

struct Segment {
  int id = 0;                 // instance id (seg image) or mask index k (mask files)
  cv::Mat mask;               // CV_8UC1, frame-sized, non-zero = in the segment
  cv::Rect bbox;              // tight bounding box of the non-zero pixels
  int pixel_count = 0;
};

struct FrameSegments {
  std::vector<Segment> segments;
  std::vector<std::string> warnings;   // e.g. an empty mask that was skipped
};

class Segmenter {
 public:
  virtual ~Segmenter() = default;
  // Throws std::runtime_error with a one-line message on unusable input (wrong size, missing file).
  virtual FrameSegments segment(const RgbdFrame& frame) const = 0;
};

// Segments from frame.seg (CV_16U instance ids): 0 = background, 65535 = robot, both ignored.
class InstanceSegmenter : public Segmenter {
 public:
  static constexpr int kRobotId = 65535;
  FrameSegments segment(const RgbdFrame& frame) const override;
};

// External masks, one folder per frame:
//   DIR/masks/000012/labels.json  {"masks":[{"file":"0.png","label":"laptop","confidence":0.91}, ...]}
//   DIR/masks/000012/0.png        8- or 16-bit single channel, frame-sized, non-zero = in the mask
// Mask k is entry k of labels.json. A frame with no detections has {"masks":[]}; a missing folder is an error.
class MaskFileSegmenter : public Segmenter {
 public:
  explicit MaskFileSegmenter(std::string dataset_dir) : dir_(std::move(dataset_dir)) {}
  FrameSegments segment(const RgbdFrame& frame) const override;

 private:
  std::string dir_;
};

// One entry of a frame's labels.json.
struct MaskFileEntry {
  std::string file;           // relative to the frame's mask folder
  std::string label;
  double confidence = 1.0;    // (0, 1]
};
// Path of the frame's mask folder, DIR/masks/%06d.
std::string mask_folder(const std::string& dataset_dir, int frame_index);
// Parses and validates DIR/masks/%06d/labels.json; throws std::runtime_error naming the file.
std::vector<MaskFileEntry> read_mask_labels(const std::string& dataset_dir, int frame_index);

}  // namespace semsafe::perception
