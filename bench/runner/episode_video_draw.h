// Drawing for the episode video: semantic envelopes as depth-tested wireframes projected into a
// rendered frame, coloured by their barrier value, and the text overlay of one logged step.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "bench/runner/episode_video_log.h"
#include "geometry/superquadric.h"
#include "render/rgbd_frame.h"

namespace semsafe::runner::video {

// Points on the surface of a superquadric (world frame, m): `meridians` closed curves through the
// poles and `parallels` closed curves of constant latitude, each `samples` points long.
std::vector<std::vector<Eigen::Vector3d>> superquadric_wireframe(const geometry::Superquadric& sq, int meridians = 8,
                                                                 int parallels = 4, int samples = 36);

// BGR colour of a barrier value: red at h <= 0 (and NaN, not evaluable), yellow half-way, green at
// h >= h_far.
cv::Scalar barrier_colour_bgr(double h, double h_far);

// The wireframes of a set of envelopes (each a union of superquadrics) under a fixed camera:
// projected once, then drawn per frame with the step's barrier value of each envelope. A segment
// hidden behind the rendered scene (its depth buffer) is drawn thin and dark, so the arm passing in
// front of an envelope stays visible.
class EnvelopeOverlay {
 public:
  EnvelopeOverlay(const std::vector<geometry::SuperquadricUnion>& envelopes, const render::Intrinsics& K,
                  const Eigen::Isometry3d& T_world_cam);
  // h[i] is envelope i's value; logged[i] false draws it grey (its barrier was not in the log).
  void draw(cv::Mat& bgr, const cv::Mat& depth_m, const std::vector<double>& h, const std::vector<bool>& logged,
            double h_far) const;

 private:
  struct Vertex {
    cv::Point2f pixel;
    float depth_m = 0;   // along the optical axis
    bool in_front = false;
  };
  std::vector<std::vector<std::vector<Vertex>>> polylines_;   // envelope -> polyline -> vertex
};

// What the text overlay says besides the step itself.
struct OverlayHeader {
  std::string scene, held, filter;
  int total_steps = 0;
  double h_far = 0.5;
};

// Time, filter and status, the smallest h of each kind with its barrier's name, a colour legend,
// and a red border with a banner when the step violates the ground truth.
void draw_step_overlay(cv::Mat& bgr, const LoggedStep& step, int step_index, const OverlayHeader& header);

}  // namespace semsafe::runner::video
