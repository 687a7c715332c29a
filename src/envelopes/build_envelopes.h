// The envelope stage: from objects (name, label, part point sets; ground truth or perception) and
// the semantic context, the semantic envelopes (one per unsafe (object, relation) pair, with the
// object's caution flag) and the environment-collision envelopes (every object, always) that the
// safety filter turns into barriers.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "envelopes/envelope_fitter.h"
#include "envelopes/point_ops.h"
#include "envelopes/spatial_relations.h"
#include "geometry/superquadric.h"
#include "llm/context/semantic_context.h"

namespace semsafe::envelopes {

struct ObjectPoints {
  std::string name;                 // unique in the scene, e.g. "book_2"
  std::string label;                // semantic class, matched against the context's labels
  bool is_support = false;          // table / counter: the surface "under" stops at
  std::vector<PointSet> parts;      // world-frame points per part (>= 4 each)
};

struct SemanticEnvelope {
  std::string object, label;
  context::SpatialRelation relation;
  bool caution = false;
  geometry::SuperquadricUnion members;
  std::string name() const;         // "<object>_<relation>", e.g. "laptop_above"
};

struct EnvironmentEnvelope {
  std::string object, label;
  bool caution = false;
  geometry::SuperquadricUnion members;   // one per part
};

struct Envelopes {
  std::vector<SemanticEnvelope> semantic;
  std::vector<EnvironmentEnvelope> environment;
};

struct EnvelopeSettings {
  double semantic_margin_m = 0.02;      // fit margin of semantic members
  double environment_margin_m = 0.01;   // fit margin of environment members (sphere radii come on top)
  RelationSettings relations;
};

// How a context's object labels are matched to the objects' labels: case-insensitively, otherwise
// as written. Every check of a context against a scene must use this, or it disagrees with the
// envelopes built here.
bool same_label(std::string_view a, std::string_view b);

// Labels match by same_label. An object whose label the context does not mention gets no
// semantic envelope but always an environment envelope. Throws std::invalid_argument naming the
// object for a part with fewer than 4 points or non-finite coordinates, or duplicate names.
Envelopes build_envelopes(const std::vector<ObjectPoints>& objects, const context::SemanticContext& context,
                          const Workspace& workspace, const EnvelopeFitter& fitter, const EnvelopeSettings& settings = {});

// Top of the support surface below an object: the highest support point inside the object's
// horizontal footprint and not above the object's bottom (+1 cm); workspace.min.z() if none.
double support_top_below(const ObjectPoints& object, const std::vector<ObjectPoints>& objects, const Workspace& workspace);

}  // namespace semsafe::envelopes
