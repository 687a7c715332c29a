// One synthetic RGB-D observation: colour, metric depth, instance segmentation and the camera
// (pinhole intrinsics, pose in the world), in the OpenCV camera convention (x right, y down, z forward).
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace semsafe::render {

struct Intrinsics {
  int width = 640, height = 480;
  double fx = 0, fy = 0, cx = 0, cy = 0;   // pixels; pixel (u, v) centre has integer coordinates
  double near_m = 0, far_m = 0;             // the depth buffer's clipping planes
};

struct RgbdFrame {
  cv::Mat color;     // CV_8UC3, RGB order
  cv::Mat depth_m;   // CV_32FC1, metres along the optical axis, 0 = no measurement
  cv::Mat seg;       // CV_16UC1, 0 none, 1..N scene object instance, 65535 robot
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
};

// Back-projects pixel (u, v) with depth z (m) to the camera frame.
inline Eigen::Vector3d back_project(const Intrinsics& K, double u, double v, double z) {
  return {(u - K.cx) / K.fx * z, (v - K.cy) / K.fy * z, z};
}

}  // namespace semsafe::render
