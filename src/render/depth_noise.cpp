#include "render/depth_noise.h"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>

namespace semsafe::render {

void apply_depth_noise(cv::Mat& depth, const DepthNoiseSettings& s, std::uint64_t seed) {
  CV_Assert(depth.type() == CV_32FC1);
  // Edge pixels: the 3x3 neighbourhood spans a jump larger than edge_jump_m, or touches a hole.
  // Holes read as +inf for the max filter and as 0 for the min filter, so both tests catch them.
  cv::Mat holes_as_far = depth.clone();
  holes_as_far.setTo(std::numeric_limits<float>::infinity(), depth <= 0.0f);
  cv::Mat local_max, local_min;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  cv::dilate(holes_as_far, local_max, kernel, {-1, -1}, 1, cv::BORDER_REPLICATE);
  cv::erode(depth, local_min, kernel, {-1, -1}, 1, cv::BORDER_REPLICATE);
  const cv::Mat edge = (local_max - local_min) > s.edge_jump_m;

  std::mt19937_64 rng(seed);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int r = 0; r < depth.rows; ++r) {
    float* row = depth.ptr<float>(r);
    const unsigned char* erow = edge.ptr<unsigned char>(r);
    for (int c = 0; c < depth.cols; ++c) {
      const float z = row[c];
      if (z <= 0.0f) continue;
      const float u = unit(rng);
      if ((erow[c] && u < s.edge_dropout_prob) || unit(rng) < s.random_dropout_prob) {
        row[c] = 0.0f;
        continue;
      }
      const double sigma = s.sigma_base_m + s.sigma_quadratic_per_m * z * z;
      row[c] = static_cast<float>(std::max(0.0, z + sigma * gauss(rng)));
    }
  }
}

}  // namespace semsafe::render
