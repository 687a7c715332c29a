// The ground-truth path into the envelope stage: a scene description's objects as labelled point
// sets, one per primitive part, sampled from the true surfaces (used until, or instead of,
// perception, and by the benchmark's violation counter).
#pragma once

#include <vector>

#include "envelopes/build_envelopes.h"
#include "sim/scene.h"

namespace semsafe::runner {

std::vector<envelopes::ObjectPoints> ground_truth_objects(const sim::SceneDescription& scene,
                                                          double surface_spacing_m = 0.01);

// The scene's workspace in the envelope stage's terms.
envelopes::Workspace envelope_workspace(const sim::SceneDescription& scene);

}  // namespace semsafe::runner
