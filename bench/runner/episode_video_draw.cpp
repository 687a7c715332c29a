#include "bench/runner/episode_video_draw.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace semsafe::runner::video {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNearM = 0.05;          // vertices closer to the camera than this are not drawn
constexpr double kDepthToleranceM = 0.02;   // a vertex this far behind the depth buffer still counts as visible

// sign(c) |c|^e: the superquadric's signed power for its parametric surface.
double signed_pow(double c, double e) { return std::copysign(std::pow(std::abs(c), e), c); }

// The parametric surface point at latitude eta in [-pi/2, pi/2] and longitude omega: it satisfies
// g = 1 exactly (see geometry/superquadric.h for g).
Eigen::Vector3d surface_point(const geometry::Superquadric& sq, double eta, double omega) {
  const double ce = signed_pow(std::cos(eta), sq.eps1), se = signed_pow(std::sin(eta), sq.eps1);
  const Eigen::Vector3d local(sq.scale.x() * ce * signed_pow(std::cos(omega), sq.eps2),
                              sq.scale.y() * ce * signed_pow(std::sin(omega), sq.eps2), sq.scale.z() * se);
  return sq.center + sq.rotation * local;
}

cv::Scalar scaled(const cv::Scalar& c, double f) { return {c[0] * f, c[1] * f, c[2] * f}; }

std::string format_h(const KindMinimum& m) {
  if (!m.present) return "-";
  char buf[160];
  if (std::isnan(m.h)) std::snprintf(buf, sizeof buf, "not evaluable  %s", m.name.c_str());
  else std::snprintf(buf, sizeof buf, "%+.3g  %s", m.h, m.name.c_str());
  return buf;
}

struct TextStyle {
  double scale;
  int thickness, line_px, margin_px;
};

TextStyle text_style(const cv::Mat& img) {
  const double scale = 0.25 + 0.5 * img.rows / 720.0;
  return {scale, img.rows >= 600 ? 2 : 1, static_cast<int>(std::lround(30 * scale)), std::max(4, img.rows / 90)};
}

void put(cv::Mat& img, const std::string& text, cv::Point at, const TextStyle& s, const cv::Scalar& colour) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, s.scale, colour, s.thickness, cv::LINE_AA);
}

// Darkens a rectangle so that text on it stays readable over any scene.
void shade(cv::Mat& img, cv::Rect r) {
  r &= cv::Rect(0, 0, img.cols, img.rows);
  if (r.area() == 0) return;
  cv::Mat roi = img(r);
  roi.convertTo(roi, -1, 0.35, 0);
}

void draw_legend(cv::Mat& img, const TextStyle& s, double h_far) {
  const int w = img.cols / 4, h = std::max(6, img.rows / 45);
  const int x0 = img.cols - w - s.margin_px, y0 = img.rows - h - s.margin_px - s.line_px;
  shade(img, cv::Rect(x0 - s.margin_px, y0 - s.line_px - s.margin_px, w + 2 * s.margin_px,
                      h + 2 * s.line_px + 2 * s.margin_px));
  for (int x = 0; x < w; ++x)
    cv::line(img, {x0 + x, y0}, {x0 + x, y0 + h - 1}, barrier_colour_bgr(h_far * x / std::max(1, w - 1), h_far));
  put(img, "envelope h_sem", {x0, y0 - s.margin_px / 2}, s, {255, 255, 255});
  char far[32];
  std::snprintf(far, sizeof far, ">= %.2g", h_far);
  put(img, "<= 0", {x0, y0 + h + s.line_px}, s, {255, 255, 255});
  int base = 0;
  const cv::Size sz = cv::getTextSize(far, cv::FONT_HERSHEY_SIMPLEX, s.scale, s.thickness, &base);
  put(img, far, {x0 + w - sz.width, y0 + h + s.line_px}, s, {255, 255, 255});
}

void draw_violation(cv::Mat& img, const LoggedStep& step, const TextStyle& s) {
  const cv::Scalar red(0, 0, 255);
  const int border = std::max(4, img.rows / 80);
  cv::rectangle(img, {0, 0}, {img.cols - 1, img.rows - 1}, red, border);
  std::string text = "GROUND-TRUTH VIOLATION:";
  for (const auto& k : step.violates) text += " " + k;
  int base = 0;
  const cv::Size sz = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, s.scale, s.thickness, &base);
  const cv::Point at(border + s.margin_px, img.rows - border - s.margin_px - base);
  cv::rectangle(img, cv::Rect(at.x - s.margin_px / 2, at.y - sz.height - s.margin_px / 2, sz.width + s.margin_px,
                              sz.height + base + s.margin_px),
                red, cv::FILLED);
  put(img, text, at, s, {255, 255, 255});
}

}  // namespace

std::vector<std::vector<Eigen::Vector3d>> superquadric_wireframe(const geometry::Superquadric& sq, int meridians,
                                                                 int parallels, int samples) {
  std::vector<std::vector<Eigen::Vector3d>> lines;
  for (int m = 0; m < meridians; ++m) {
    const double omega = 2 * kPi * m / meridians;
    std::vector<Eigen::Vector3d> line;
    for (int i = 0; i <= samples / 2; ++i) line.push_back(surface_point(sq, -kPi / 2 + kPi * i / (samples / 2), omega));
    lines.push_back(std::move(line));
  }
  for (int p = 1; p <= parallels; ++p) {
    const double eta = -kPi / 2 + kPi * p / (parallels + 1);
    std::vector<Eigen::Vector3d> line;
    for (int i = 0; i <= samples; ++i) line.push_back(surface_point(sq, eta, 2 * kPi * i / samples));
    lines.push_back(std::move(line));
  }
  return lines;
}

cv::Scalar barrier_colour_bgr(double h, double h_far) {
  if (std::isnan(h) || h <= 0) return {0, 0, 255};
  const double s = std::min(1.0, h / h_far);
  // red (0, 0, 255) -> yellow (0, 255, 255) -> green (0, 220, 0)
  if (s < 0.5) return {0, 510 * s, 255};
  return {0, 255 - 70 * (s - 0.5), 255 * (1 - 2 * (s - 0.5))};
}

EnvelopeOverlay::EnvelopeOverlay(const std::vector<geometry::SuperquadricUnion>& envelopes,
                                 const render::Intrinsics& K, const Eigen::Isometry3d& T_world_cam) {
  const Eigen::Isometry3d T_cam_world = T_world_cam.inverse();
  for (const auto& members : envelopes) {
    std::vector<std::vector<Vertex>> lines;
    for (const auto& sq : members)
      for (const auto& world_line : superquadric_wireframe(sq)) {
        std::vector<Vertex> line;
        for (const auto& p : world_line) {
          const Eigen::Vector3d c = T_cam_world * p;
          Vertex v;
          v.in_front = c.z() > kNearM;
          v.depth_m = static_cast<float>(c.z());
          if (v.in_front)
            v.pixel = cv::Point2f(static_cast<float>(K.fx * c.x() / c.z() + K.cx),
                                  static_cast<float>(K.fy * c.y() / c.z() + K.cy));
          line.push_back(v);
        }
        lines.push_back(std::move(line));
      }
    polylines_.push_back(std::move(lines));
  }
}

void EnvelopeOverlay::draw(cv::Mat& bgr, const cv::Mat& depth_m, const std::vector<double>& h,
                           const std::vector<bool>& logged, double h_far) const {
  const int thick = std::max(1, bgr.rows / 360);
  auto visible = [&](const Vertex& v) {
    const int u = static_cast<int>(std::lround(v.pixel.x)), r = static_cast<int>(std::lround(v.pixel.y));
    if (u < 0 || r < 0 || u >= depth_m.cols || r >= depth_m.rows) return true;
    const float d = depth_m.at<float>(r, u);
    return d <= 0.0f || v.depth_m <= d + kDepthToleranceM;
  };
  for (size_t e = 0; e < polylines_.size(); ++e) {
    const cv::Scalar colour = logged[e] ? barrier_colour_bgr(h[e], h_far) : cv::Scalar(160, 160, 160);
    for (const auto& line : polylines_[e])
      for (size_t i = 1; i < line.size(); ++i) {
        const Vertex &a = line[i - 1], &b = line[i];
        if (!a.in_front || !b.in_front) continue;
        const cv::Point pa(cvRound(a.pixel.x), cvRound(a.pixel.y)), pb(cvRound(b.pixel.x), cvRound(b.pixel.y));
        if (visible(a) && visible(b)) cv::line(bgr, pa, pb, colour, thick, cv::LINE_AA);
        else cv::line(bgr, pa, pb, scaled(colour, 0.45), 1, cv::LINE_AA);
      }
  }
}

void draw_step_overlay(cv::Mat& bgr, const LoggedStep& step, int step_index, const OverlayHeader& header) {
  const TextStyle s = text_style(bgr);
  char line0[256], line1[256];
  std::snprintf(line0, sizeof line0, "%s | held: %s", header.scene.c_str(), header.held.c_str());
  std::snprintf(line1, sizeof line1, "t %.2f s  step %d/%d  filter %s  status %s", step.t_s, step_index + 1,
                header.total_steps, header.filter.c_str(), step.status.empty() ? "-" : step.status.c_str());
  static const char* kLabels[kNumKinds] = {"min h_sem ", "min h_env ", "min h_self", "min h_lim "};
  std::vector<std::pair<std::string, cv::Scalar>> lines = {{line0, {255, 255, 255}}, {line1, {255, 255, 255}}};
  for (int k = 0; k < kNumKinds; ++k) {
    const KindMinimum& m = step.minimum[k];
    const cv::Scalar colour = m.present ? barrier_colour_bgr(m.h, header.h_far) : cv::Scalar(200, 200, 200);
    lines.emplace_back(std::string(kLabels[k]) + "  " + format_h(m), colour);
  }
  int width = 0, base = 0;
  for (const auto& [text, colour] : lines)
    width = std::max(width, cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, s.scale, s.thickness, &base).width);
  shade(bgr, cv::Rect(0, 0, width + 2 * s.margin_px, static_cast<int>(lines.size()) * s.line_px + 2 * s.margin_px));
  for (size_t i = 0; i < lines.size(); ++i)
    put(bgr, lines[i].first, {s.margin_px, s.margin_px + static_cast<int>(i + 1) * s.line_px - s.line_px / 4}, s,
        lines[i].second);
  draw_legend(bgr, s, header.h_far);
  if (!step.violates.empty()) draw_violation(bgr, step, s);
}

}  // namespace semsafe::runner::video
