#include "perception/rgbd_frame.h"

#include <cmath>
#include <stdexcept>

namespace semsafe::perception {

void validate_intrinsics(const CameraIntrinsics& k, const std::string& where) {
  if (k.width <= 0 || k.height <= 0)
    throw std::invalid_argument(where + ": image size " + std::to_string(k.width) + "x" +
                                std::to_string(k.height) + " is not positive");
  if (!(k.fx > 0) || !(k.fy > 0))
    throw std::invalid_argument(where + ": focal lengths fx, fy must be positive and finite");
  if (!std::isfinite(k.cx) || !std::isfinite(k.cy))
    throw std::invalid_argument(where + ": principal point cx, cy must be finite");
  if (!(k.depth_scale > 0) || !std::isfinite(k.depth_scale))
    throw std::invalid_argument(where + ": depth_scale must be positive");
}

bool is_rigid_transform(const Eigen::Isometry3d& T, double tol) {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > tol) return false;
  return std::abs(R.determinant() - 1.0) <= tol;
}

void validate_frame(const RgbdFrame& frame, const CameraIntrinsics& k, const std::string& where) {
  const std::string size = std::to_string(k.width) + "x" + std::to_string(k.height);
  if (frame.depth_m.empty()) throw std::invalid_argument(where + ": depth image is missing");
  if (frame.depth_m.type() != CV_32FC1)
    throw std::invalid_argument(where + ": depth image must be CV_32FC1 metres");
  if (frame.depth_m.cols != k.width || frame.depth_m.rows != k.height)
    throw std::invalid_argument(where + ": depth image is " + std::to_string(frame.depth_m.cols) + "x" +
                                std::to_string(frame.depth_m.rows) + ", expected " + size);
  if (!frame.seg.empty()) {
    if (frame.seg.type() != CV_16UC1)
      throw std::invalid_argument(where + ": segmentation image must be 16-bit single channel");
    if (frame.seg.cols != k.width || frame.seg.rows != k.height)
      throw std::invalid_argument(where + ": segmentation image is " + std::to_string(frame.seg.cols) + "x" +
                                  std::to_string(frame.seg.rows) + ", expected " + size);
  }
  if (!is_rigid_transform(frame.T_world_cam))
    throw std::invalid_argument(where + ": camera pose is not a rigid transform (rotation not orthonormal)");
}

}  // namespace semsafe::perception
