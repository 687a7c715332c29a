// Writes synthetic frames as a dataset folder in the semsafe-rgbd-1 layout (and external-segmenter
// masks), so that the reader, the mask files and the pipeline are tested on files.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "perception/dataset_reader.h"
#include "perception/rgbd_frame.h"

namespace semsafe::perception::testing {

namespace fs = std::filesystem;

// A fresh, empty directory under the system temp dir, removed at scope exit.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    path = fs::temp_directory_path() / ("semsafe_perception_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string str() const { return path.string(); }
};

inline std::string frame_name(int i) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06d", i);
  return buf;
}

inline void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// Writes frames (depth in mm, seg if present) and every metadata file.
inline void write_dataset(const fs::path& dir, const std::vector<RgbdFrame>& frames, const CameraIntrinsics& k,
                          const std::vector<DatasetObjectInfo>& objects, bool with_seg = true) {
  fs::create_directories(dir / "color");
  fs::create_directories(dir / "depth");
  if (with_seg) fs::create_directories(dir / "seg");
  std::string poses, assoc;
  for (size_t i = 0; i < frames.size(); ++i) {
    const std::string n = frame_name(static_cast<int>(i));
    cv::Mat depth_mm;
    frames[i].depth_m.convertTo(depth_mm, CV_16UC1, k.depth_scale);
    cv::imwrite((dir / "depth" / (n + ".png")).string(), depth_mm);
    cv::imwrite((dir / "color" / (n + ".png")).string(), cv::Mat(k.height, k.width, CV_8UC3, cv::Scalar(90, 90, 90)));
    if (with_seg) cv::imwrite((dir / "seg" / (n + ".png")).string(), frames[i].seg);
    const Eigen::Quaterniond q(frames[i].T_world_cam.linear());
    const Eigen::Vector3d t = frames[i].T_world_cam.translation();
    char line[256];
    std::snprintf(line, sizeof(line), "%zu %.9f %.9f %.9f %.12f %.12f %.12f %.12f\n", i, t.x(), t.y(), t.z(), q.x(), q.y(),
                  q.z(), q.w());
    poses += line;
    assoc += std::to_string(i) + " color/" + n + ".png depth/" + n + ".png" + (with_seg ? " seg/" + n + ".png" : "") + "\n";
  }
  write_text(dir / "poses.txt", poses);
  write_text(dir / "associations.txt", assoc);
  nlohmann::json meta = {{"format", "semsafe-rgbd-1"}, {"scene", "synthetic"}, {"seed", 0}, {"frames", frames.size()}};
  write_text(dir / "dataset.json", meta.dump());
  nlohmann::json intr = {{"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy},
                         {"cx", k.cx},       {"cy", k.cy},         {"depth_scale", k.depth_scale}};
  write_text(dir / "intrinsics.json", intr.dump());
  if (!objects.empty()) {
    nlohmann::json objs = nlohmann::json::array();
    for (const auto& o : objects) objs.push_back({{"instance_id", o.instance_id}, {"name", o.name}, {"label", o.label}});
    write_text(dir / "objects.json", objs.dump());
  }
}

// External-segmenter masks from the seg images: masks/%06d/<k>.png + labels.json.
inline void write_masks_from_seg(const fs::path& dir, const std::vector<RgbdFrame>& frames,
                                 const std::vector<DatasetObjectInfo>& objects, double confidence) {
  for (size_t i = 0; i < frames.size(); ++i) {
    const fs::path folder = dir / "masks" / frame_name(static_cast<int>(i));
    fs::create_directories(folder);
    nlohmann::json entries = nlohmann::json::array();
    for (const auto& o : objects) {
      const cv::Mat mask = frames[i].seg == o.instance_id;
      if (cv::countNonZero(mask) == 0) continue;
      const std::string file = std::to_string(entries.size()) + ".png";
      cv::imwrite((folder / file).string(), mask);
      entries.push_back({{"file", file}, {"label", o.label}, {"confidence", confidence}});
    }
    write_text(folder / "labels.json", nlohmann::json{{"masks", entries}}.dump());
  }
}

}  // namespace semsafe::perception::testing
