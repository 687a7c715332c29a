// Synthetic inputs for the perception tests: surface samples of boxes, cylinders and ellipsoids,
// and a ray-cast RGB-D camera over a scene of oriented boxes (depth + instance ids), so that the
// pipeline can be tested without the renderer.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "perception/dataset_reader.h"
#include "perception/rgbd_frame.h"

namespace semsafe::perception::testing {

using Points = std::vector<Eigen::Vector3d>;

inline Eigen::Isometry3d make_pose(const Eigen::Vector3d& t, const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ(),
                                   double angle_rad = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

inline void add_noise(Points& pts, double sigma_m, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, sigma_m);
  for (auto& p : pts) p += Eigen::Vector3d(n(rng), n(rng), n(rng));
}

// Points on the faces of a box with half-extents `half`, on a grid of about spacing_m.
inline Points sample_box(const Eigen::Vector3d& half, const Eigen::Isometry3d& pose, double spacing_m,
                         bool with_bottom = true) {
  Points pts;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      if (!with_bottom && axis == 2 && sign < 0) continue;
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      const int na = std::max(2, static_cast<int>(std::ceil(2 * half(a) / spacing_m)));
      const int nb = std::max(2, static_cast<int>(std::ceil(2 * half(b) / spacing_m)));
      for (int i = 0; i <= na; ++i)
        for (int j = 0; j <= nb; ++j) {
          Eigen::Vector3d p;
          p(axis) = sign * half(axis);
          p(a) = -half(a) + 2 * half(a) * i / na;
          p(b) = -half(b) + 2 * half(b) * j / nb;
          pts.push_back(pose * p);
        }
    }
  return pts;
}

// Cylinder along the local z axis: side and both caps.
inline Points sample_cylinder(double radius, double half_height, const Eigen::Isometry3d& pose, double spacing_m) {
  Points pts;
  const int n_around = std::max(8, static_cast<int>(std::ceil(2 * M_PI * radius / spacing_m)));
  const int n_up = std::max(2, static_cast<int>(std::ceil(2 * half_height / spacing_m)));
  for (int i = 0; i < n_around; ++i) {
    const double th = 2 * M_PI * i / n_around;
    for (int j = 0; j <= n_up; ++j)
      pts.push_back(pose * Eigen::Vector3d(radius * std::cos(th), radius * std::sin(th), -half_height + 2 * half_height * j / n_up));
  }
  for (double r = spacing_m; r < radius; r += spacing_m) {
    const int n = std::max(6, static_cast<int>(std::ceil(2 * M_PI * r / spacing_m)));
    for (int i = 0; i < n; ++i) {
      const double th = 2 * M_PI * i / n;
      for (double z : {-half_height, half_height}) pts.push_back(pose * Eigen::Vector3d(r * std::cos(th), r * std::sin(th), z));
    }
  }
  return pts;
}

inline Points sample_ellipsoid(const Eigen::Vector3d& half, const Eigen::Isometry3d& pose, int n, std::mt19937_64& rng) {
  Points pts;
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d d(g(rng), g(rng), g(rng));
    d.normalize();
    pts.push_back(pose * Eigen::Vector3d(half.cwiseProduct(d)));
  }
  return pts;
}

// A scene of oriented boxes, ray-cast into depth and instance-id images.
struct SyntheticBox {
  int instance_id;
  Eigen::Vector3d half;
  Eigen::Isometry3d pose;
};

inline CameraIntrinsics make_intrinsics(int width, int height, double fovy_deg = 58.0) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fy = 0.5 * height / std::tan(0.5 * fovy_deg * M_PI / 180.0);
  k.fx = k.fy;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

// Camera at eye looking at target, OpenCV axes (x right, y down, z forward), world z up.
inline Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

// Slab-test ray casting; depth is the camera-frame z of the nearest hit.
inline RgbdFrame render_boxes(const std::vector<SyntheticBox>& boxes, const CameraIntrinsics& k,
                              const Eigen::Isometry3d& T_world_cam, int index = 0) {
  RgbdFrame f;
  f.index = index;
  f.T_world_cam = T_world_cam;
  f.depth_m = cv::Mat::zeros(k.height, k.width, CV_32FC1);
  f.seg = cv::Mat::zeros(k.height, k.width, CV_16UC1);
  std::vector<Eigen::Isometry3d> box_from_cam;
  for (const auto& b : boxes) box_from_cam.push_back(b.pose.inverse() * T_world_cam);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray_cam((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      double best = 1e9;
      int best_id = 0;
      for (size_t bi = 0; bi < boxes.size(); ++bi) {
        const auto& b = boxes[bi];
        const Eigen::Vector3d o = box_from_cam[bi].translation();
        const Eigen::Vector3d d = box_from_cam[bi].linear() * ray_cam;   // z-scaled ray: t is camera depth
        double t0 = 0.0, t1 = 1e9;
        bool hit = true;
        for (int a = 0; a < 3 && hit; ++a) {
          if (std::abs(d(a)) < 1e-12) {
            hit = std::abs(o(a)) <= b.half(a);
            continue;
          }
          double ta = (-b.half(a) - o(a)) / d(a), tb = (b.half(a) - o(a)) / d(a);
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
          hit = t0 <= t1;
        }
        if (hit && t0 > 1e-6 && t0 < best) best = t0, best_id = b.instance_id;
      }
      if (best_id != 0) {
        f.depth_m.at<float>(v, u) = static_cast<float>(best);
        f.seg.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(best_id);
      }
    }
  return f;
}

// Distance-dependent Gaussian depth noise (sigma = a + b z^2) and dropouts at depth edges.
inline void add_depth_noise(RgbdFrame& f, std::mt19937_64& rng, double a = 0.001, double b = 0.002,
                            double edge_jump_m = 0.03) {
  std::normal_distribution<double> n(0.0, 1.0);
  const cv::Mat clean = f.depth_m.clone();
  for (int v = 0; v < clean.rows; ++v)
    for (int u = 0; u < clean.cols; ++u) {
      const float z = clean.at<float>(v, u);
      if (z <= 0) continue;
      bool edge = false;
      for (int dv = -1; dv <= 1 && !edge; ++dv)
        for (int du = -1; du <= 1 && !edge; ++du) {
          const int vv = std::clamp(v + dv, 0, clean.rows - 1), uu = std::clamp(u + du, 0, clean.cols - 1);
          edge = std::abs(clean.at<float>(vv, uu) - z) > edge_jump_m;
        }
      f.depth_m.at<float>(v, u) = edge ? 0.0f : static_cast<float>(z + (a + b * z * z) * n(rng));
    }
}

// Perturbs a pose by about trans_m and rot_rad (camera-pose noise).
inline Eigen::Isometry3d perturb(const Eigen::Isometry3d& T, double trans_m, double rot_rad, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Isometry3d P = T;
  const Eigen::Vector3d w(n(rng), n(rng), n(rng));
  P.linear() = T.linear() * Eigen::AngleAxisd(rot_rad, w.normalized()).toRotationMatrix();
  P.translation() += trans_m * Eigen::Vector3d(n(rng), n(rng), n(rng)) / std::sqrt(3.0);
  return P;
}

struct SyntheticScene {
  std::vector<SyntheticBox> boxes;
  std::vector<DatasetObjectInfo> objects;   // same order as boxes
};

// A table with a book and a box-shaped appliance, 30 cm apart.
inline SyntheticScene tabletop_scene() {
  SyntheticScene s;
  s.boxes = {{1, {0.5, 0.4, 0.02}, make_pose({0.5, 0.0, -0.02})},
             {2, {0.10, 0.07, 0.02}, make_pose({0.45, 0.15, 0.02}, Eigen::Vector3d::UnitZ(), 0.3)},
             {3, {0.08, 0.06, 0.07}, make_pose({0.55, -0.15, 0.07}, Eigen::Vector3d::UnitZ(), -0.2)}};
  s.objects = {{1, "table", "table"}, {2, "book", "books"}, {3, "toaster", "toaster"}};
  return s;
}

struct OrbitOptions {
  int frames = 8;
  double radius_m = 0.9, height_m = 0.6;
  double azimuth_start_deg = 120, azimuth_end_deg = 240;
  bool depth_noise = false;
  double pose_noise_m = 0.0, pose_noise_deg = 0.0;   // on the reported pose, not the rendered one
  std::uint64_t seed = 0;
};

inline std::vector<RgbdFrame> orbit_frames(const SyntheticScene& scene, const CameraIntrinsics& k, const OrbitOptions& o) {
  std::vector<RgbdFrame> frames;
  std::mt19937_64 rng(o.seed);
  const Eigen::Vector3d target(0.5, 0.0, 0.03);
  for (int i = 0; i < o.frames; ++i) {
    const double a = (o.azimuth_start_deg + (o.azimuth_end_deg - o.azimuth_start_deg) * i / std::max(1, o.frames - 1)) * M_PI / 180.0;
    const Eigen::Vector3d eye = target + Eigen::Vector3d(o.radius_m * std::cos(a), o.radius_m * std::sin(a), o.height_m);
    RgbdFrame f = render_boxes(scene.boxes, k, look_at(eye, target), i);
    if (o.depth_noise) add_depth_noise(f, rng);
    if (o.pose_noise_m > 0 || o.pose_noise_deg > 0)
      f.T_world_cam = perturb(f.T_world_cam, o.pose_noise_m, o.pose_noise_deg * M_PI / 180.0, rng);
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace semsafe::perception::testing
