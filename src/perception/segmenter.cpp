#include "perception/segmenter.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <filesystem>
#include <algorithm>
#include <set>
#include <stdexcept>

#include "core/io.h"

namespace semsafe::perception {
namespace {

namespace fs = std::filesystem;

void finish_bbox(Segment& s) {
  if (s.pixel_count > 0) s.bbox = cv::boundingRect(s.mask);
}

}  // namespace

cv::Mat Segment::materialized_mask() const {
  if (!mask.empty() || id_image.empty()) return mask;
  return id_image == id;
}

FrameSegments InstanceSegmenter::segment(const RgbdFrame& frame) const {
  if (frame.seg.empty() || frame.seg.type() != CV_16UC1)
    throw std::runtime_error("frame " + std::to_string(frame.index) +
                             ": no 16-bit instance segmentation image for InstanceSegmenter");
  // One pass for pixel counts and bounding boxes. Ids come in runs along a row, so the last id's
  // slot is cached and the short list of ids is searched only when the id changes.
  struct Box {
    int count = 0, u0 = 1 << 30, v0 = 1 << 30, u1 = -1, v1 = -1;
  };
  std::vector<int> ids;
  std::vector<Box> boxes;
  int last_id = -1;
  size_t last_slot = 0;
  for (int v = 0; v < frame.seg.rows; ++v) {
    const auto* row = frame.seg.ptr<std::uint16_t>(v);
    for (int u = 0; u < frame.seg.cols; ++u) {
      const int id = row[u];
      if (id == 0 || id == kRobotId) continue;
      if (id != last_id) {
        last_slot = static_cast<size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin());
        if (last_slot == ids.size()) {
          ids.push_back(id);
          boxes.emplace_back();
        }
        last_id = id;
      }
      Box& b = boxes[last_slot];
      ++b.count;
      b.u0 = std::min(b.u0, u);
      b.u1 = std::max(b.u1, u);
      b.v0 = std::min(b.v0, v);
      b.v1 = std::max(b.v1, v);
    }
  }
  FrameSegments out;
  for (size_t i = 0; i < boxes.size(); ++i) {
    Segment s;
    s.id = ids[i];
    s.id_image = frame.seg;
    s.pixel_count = boxes[i].count;
    s.bbox = cv::Rect(boxes[i].u0, boxes[i].v0, boxes[i].u1 - boxes[i].u0 + 1, boxes[i].v1 - boxes[i].v0 + 1);
    out.segments.push_back(std::move(s));
  }
  std::sort(out.segments.begin(), out.segments.end(), [](const Segment& a, const Segment& b) { return a.id < b.id; });
  return out;
}

std::string mask_folder(const std::string& dataset_dir, int frame_index) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06d", frame_index);
  return (fs::path(dataset_dir) / "masks" / name).string();
}

std::vector<MaskFileEntry> read_mask_labels(const std::string& dataset_dir, int frame_index) {
  const std::string folder = mask_folder(dataset_dir, frame_index);
  const std::string path = (fs::path(folder) / "labels.json").string();
  if (!fs::is_directory(folder))
    throw std::runtime_error(folder + ": missing mask folder for frame " + std::to_string(frame_index) +
                             " (a frame without detections needs labels.json with \"masks\":[])");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(core::read_text_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object() || !j.contains("masks") || !j["masks"].is_array())
    throw std::runtime_error(path + ": expected {\"masks\":[...]}");
  std::vector<MaskFileEntry> entries;
  std::set<std::string> files;
  for (size_t k = 0; k < j["masks"].size(); ++k) {
    const auto& e = j["masks"][k];
    const std::string where = path + " mask " + std::to_string(k);
    MaskFileEntry m;
    if (!e.is_object() || !e.contains("file") || !e["file"].is_string() || !e.contains("label") ||
        !e["label"].is_string())
      throw std::runtime_error(where + ": needs string fields \"file\" and \"label\"");
    m.file = e["file"].get<std::string>();
    m.label = e["label"].get<std::string>();
    if (m.label.empty()) throw std::runtime_error(where + ": empty label");
    if (e.contains("confidence")) {
      if (!e["confidence"].is_number()) throw std::runtime_error(where + ": \"confidence\" must be a number");
      m.confidence = e["confidence"].get<double>();
      if (!(m.confidence > 0.0 && m.confidence <= 1.0))
        throw std::runtime_error(where + ": confidence must be in (0, 1]");
    }
    if (!files.insert(m.file).second) throw std::runtime_error(where + ": file \"" + m.file + "\" listed twice");
    entries.push_back(m);
  }
  return entries;
}

FrameSegments MaskFileSegmenter::segment(const RgbdFrame& frame) const {
  const auto entries = read_mask_labels(dir_, frame.index);
  const std::string folder = mask_folder(dir_, frame.index);
  FrameSegments out;
  for (size_t k = 0; k < entries.size(); ++k) {
    const std::string path = (fs::path(folder) / entries[k].file).string();
    const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (raw.empty()) throw std::runtime_error(path + ": missing or not an image");
    if (raw.channels() != 1) throw std::runtime_error(path + ": mask must be single-channel");
    if (raw.cols != frame.depth_m.cols || raw.rows != frame.depth_m.rows)
      throw std::runtime_error(path + ": mask is " + std::to_string(raw.cols) + "x" + std::to_string(raw.rows) +
                               ", depth is " + std::to_string(frame.depth_m.cols) + "x" +
                               std::to_string(frame.depth_m.rows));
    Segment s;
    s.id = static_cast<int>(k);
    s.mask = raw != 0;   // CV_8UC1 0/255
    s.pixel_count = cv::countNonZero(s.mask);
    if (s.pixel_count == 0) {
      out.warnings.push_back(path + ": empty mask (label \"" + entries[k].label + "\"), skipped");
      continue;
    }
    finish_bbox(s);
    out.segments.push_back(std::move(s));
  }
  return out;
}

}  // namespace semsafe::perception
