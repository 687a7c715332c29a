// One RGB-D frame as perception consumes it (decoded images + camera pose) and the pinhole
// intrinsics; independent of the renderer so that recorded data and tests need no simulator.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <string>

namespace semsafe::perception {

struct CameraIntrinsics {
  int width = 0, height = 0;         // pixels
  double fx = 0, fy = 0, cx = 0, cy = 0;   // pixels; OpenCV convention (x right, y down, z forward)
  double depth_scale = 1000.0;       // depth PNG units per metre
};

struct RgbdFrame {
  int index = 0;                     // frame number in the dataset
  cv::Mat color;                     // CV_8UC3 RGB, may be empty (perception does not need it)
  cv::Mat depth_m;                   // CV_32FC1 metres, 0 = no measurement
  cv::Mat seg;                       // CV_16UC1 instance ids (simulation), empty for recordings
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();   // camera-to-world
};

// Throws std::invalid_argument naming `where` if the intrinsics are not usable (sizes, focal lengths).
void validate_intrinsics(const CameraIntrinsics& k, const std::string& where);

// Throws std::invalid_argument naming `where` if the depth image is not CV_32FC1 of the intrinsics'
// size, if the pose is not a rigid transform (R^T R = I and det R = +1 within 1e-3, finite
// translation), or if a present seg image has the wrong type or size.
void validate_frame(const RgbdFrame& frame, const CameraIntrinsics& k, const std::string& where);

// True if the linear part is a rotation within tol (orthonormal, det +1) and everything is finite.
bool is_rigid_transform(const Eigen::Isometry3d& T, double tol = 1e-3);

}  // namespace semsafe::perception
