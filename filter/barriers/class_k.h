// Class-K functions alpha(h) of the CBF conditions hdot >= -alpha(h), configurable per constraint.
// The paper uses alpha(h) = h^2 for the semantic barriers and alpha_c(h) = h^2/4 with caution.
#pragma once

#include <string_view>
#include <optional>

namespace semsafe::filter {

enum class ClassKShape {
  kQuadratic,   // gamma * h * |h|: the paper's h^2, odd for h < 0 so a violated barrier is pushed back
  kLinear,      // gamma * h
};
std::string_view to_string(ClassKShape s);
std::optional<ClassKShape> parse_class_k_shape(std::string_view name);   // "quadratic", "linear"

struct ClassK {
  ClassKShape shape = ClassKShape::kQuadratic;
  double gamma = 1.0;    // gain; units 1/s (linear) or 1/(s * h-unit) (quadratic)
  double weight = 1.0;   // caution weight w in (0, 1]: alpha_c = w * alpha

  // weight * gamma * shape(h); +inf above 1e12 (a far barrier: its row can never bind and is
  // dropped), at least -1e12 (a deeply violated one asks for a finite push back).
  double operator()(double h) const;
  ClassK with_weight(double w) const { ClassK k = *this; k.weight = w; return k; }
  // gamma > 0, weight in (0, 1], both finite.
  bool valid() const;
};

}  // namespace semsafe::filter
