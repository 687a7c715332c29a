// A time-of-flight-like depth noise model: distance-dependent Gaussian noise and dropouts at depth
// discontinuities (mixed pixels), seeded so that a dataset is reproducible.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

namespace semsafe::render {

struct DepthNoiseSettings {
  double sigma_base_m = 0.0012;         // sigma(z) = sigma_base + sigma_quadratic * z^2
  double sigma_quadratic_per_m = 0.0019;
  double edge_jump_m = 0.04;            // a neighbour differing by more than this makes an edge
  double edge_dropout_prob = 0.6;       // chance that an edge pixel reads no depth
  double random_dropout_prob = 0.002;   // chance that any pixel reads no depth
};

// Applies the noise in place to a CV_32FC1 depth image (0 = no measurement stays 0).
void apply_depth_noise(cv::Mat& depth_m, const DepthNoiseSettings& settings, std::uint64_t seed);

}  // namespace semsafe::render
