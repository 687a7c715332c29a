#include "render/depth_noise.h"

#include <cmath>
#include <random>

namespace semsafe::render {

void apply_depth_noise(cv::Mat& depth, const DepthNoiseSettings& s, std::uint64_t seed) {
  CV_Assert(depth.type() == CV_32FC1);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const cv::Mat clean = depth.clone();
  for (int r = 0; r < depth.rows; ++r) {
    float* row = depth.ptr<float>(r);
    for (int c = 0; c < depth.cols; ++c) {
      const float z = clean.at<float>(r, c);
      if (z <= 0.0f) continue;
      bool edge = false;
      for (int dr = -1; dr <= 1 && !edge; ++dr)
        for (int dc = -1; dc <= 1 && !edge; ++dc) {
          const int rr = r + dr, cc = c + dc;
          if (rr < 0 || cc < 0 || rr >= depth.rows || cc >= depth.cols) continue;
          const float zn = clean.at<float>(rr, cc);
          edge = zn <= 0.0f || std::abs(zn - z) > s.edge_jump_m;
        }
      const double u = unit(rng);
      const double n = gauss(rng);
      if ((edge && u < s.edge_dropout_prob) || unit(rng) < s.random_dropout_prob) {
        row[c] = 0.0f;
        continue;
      }
      const double sigma = s.sigma_base_m + s.sigma_quadratic_per_m * z * z;
      row[c] = static_cast<float>(std::max(0.0, z + sigma * n));
    }
  }
}

}  // namespace semsafe::render
