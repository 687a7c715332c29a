#include "filter/barriers/class_k.h"

#include <algorithm>
#include <cmath>

namespace semsafe::filter {

namespace {
constexpr double kAlphaCap = 1e12;
}

std::string_view to_string(ClassKShape s) { return s == ClassKShape::kQuadratic ? "quadratic" : "linear"; }

std::optional<ClassKShape> parse_class_k_shape(std::string_view name) {
  if (name == "quadratic") return ClassKShape::kQuadratic;
  if (name == "linear") return ClassKShape::kLinear;
  return std::nullopt;
}

double ClassK::operator()(double h) const {
  const double shaped = shape == ClassKShape::kQuadratic ? h * std::fabs(h) : h;
  return std::clamp(weight * gamma * shaped, -kAlphaCap, kAlphaCap);
}

bool ClassK::valid() const {
  return std::isfinite(gamma) && gamma > 0.0 && std::isfinite(weight) && weight > 0.0 && weight <= 1.0;
}

}  // namespace semsafe::filter
