#include "filter/barriers/class_k.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  const double alpha = weight * gamma * shaped;
  // Far side: +inf, not a cap. A capped alpha made a far row of a thin object bind (its gradient,
  // like h = g - 1, grows without bound: a 2 mm string 0.5 m away blocked the approach); with
  // b = -inf no command violates the row and ConstraintRows drops it.
  if (alpha > kAlphaCap) return std::numeric_limits<double>::infinity();
  return std::max(alpha, -kAlphaCap);   // a deeply violated barrier still asks for a finite push back
}

bool ClassK::valid() const {
  return std::isfinite(gamma) && gamma > 0.0 && std::isfinite(weight) && weight > 0.0 && weight <= 1.0;
}

}  // namespace semsafe::filter
