// Semantic-context adapter: turns the envelope stage's output and the semantic context S(o) into
// what the filter enforces: which semantic rows exist (one envelope per unsafe (object, relation)),
// the class-K function per object (alpha_c = caution_weight * alpha where S_b says caution, for
// the semantic and the environment rows of that object) and the rotation weights from S_T.
#pragma once

#include <string>
#include <vector>

#include "envelopes/build_envelopes.h"
#include "filter/filter_scene.h"
#include "filter/filter_settings.h"
#include "llm/context/semantic_context.h"

namespace semsafe::filter {

// w_rot = settings.w_rot_constrained for constrained rotation, 0 for free rotation.
Eigen::Vector2d rotation_weights(const context::SemanticContext& c, const FilterSettings& s);

FilterScene make_filter_scene(const envelopes::Envelopes& envelopes, const context::SemanticContext& c,
                              const FilterSettings& s, const HeldObject& held,
                              const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity());

// One part of a held object as a box in the TCP frame (other primitives: their bounding box).
struct HeldPartBox {
  Eigen::Vector3d center_tcp;
  Eigen::Vector3d half_extents;
  Eigen::Matrix3d rotation_tcp = Eigen::Matrix3d::Identity();
};
// Held object for the filter: the 8 corners of each part as semantic points, and per part a row
// of spheres along its longest axis that covers the box (each sphere holds its slice of the box).
HeldObject make_held_object(const std::string& name, const std::vector<HeldPartBox>& parts);

}  // namespace semsafe::filter
