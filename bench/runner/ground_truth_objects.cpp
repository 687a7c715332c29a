#include "bench/runner/ground_truth_objects.h"

namespace semsafe::runner {

std::vector<envelopes::ObjectPoints> ground_truth_objects(const sim::SceneDescription& scene, double spacing) {
  std::vector<envelopes::ObjectPoints> out;
  for (const auto& o : scene.objects) {
    envelopes::ObjectPoints p;
    p.name = o.name;
    p.label = o.label;
    p.is_support = o.is_support;
    for (const auto& part : o.parts) p.parts.push_back(part.sample_surface(spacing));
    out.push_back(std::move(p));
  }
  return out;
}

envelopes::Workspace envelope_workspace(const sim::SceneDescription& scene) {
  envelopes::Workspace w;
  w.min = scene.workspace.min;
  w.max = scene.workspace.max;
  return w;
}

}  // namespace semsafe::runner
