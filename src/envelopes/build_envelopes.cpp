#include "envelopes/build_envelopes.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <stdexcept>

namespace semsafe::envelopes {
namespace {

void check_object(const ObjectPoints& o) {
  if (o.parts.empty()) throw std::invalid_argument("build_envelopes: object " + o.name + " has no parts");
  for (std::size_t p = 0; p < o.parts.size(); ++p) check_points(o.parts[p], "build_envelopes: object " + o.name + " part " + std::to_string(p));
}

bool caution_for(const context::SemanticContext& c, const std::string& label) {
  return std::any_of(c.caution.begin(), c.caution.end(),
                     [&](const context::CautionEntry& e) { return e.caution && same_label(e.object, label); });
}

std::vector<context::SpatialRelation> unsafe_relations_for(const context::SemanticContext& c, const std::string& label) {
  std::vector<context::SpatialRelation> out;
  for (const auto& u : c.unsafe_relations) {
    if (same_label(u.object, label) && std::find(out.begin(), out.end(), u.relation) == out.end()) out.push_back(u.relation);
  }
  return out;
}

}  // namespace

bool same_label(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](unsigned char x, unsigned char y) {
           return std::tolower(x) == std::tolower(y);
         });
}

std::string SemanticEnvelope::name() const { return object + "_" + std::string(context::to_string(relation)); }

double support_top_below(const ObjectPoints& object, const std::vector<ObjectPoints>& objects, const Workspace& ws) {
  const Bounds b = bounds_of(concatenate(object.parts));
  double top = ws.min.z();
  for (const ObjectPoints& s : objects) {
    if (!s.is_support || s.name == object.name) continue;
    for (const PointSet& part : s.parts) {
      for (const auto& p : part) {
        const bool in_footprint = p.x() >= b.min.x() && p.x() <= b.max.x() && p.y() >= b.min.y() && p.y() <= b.max.y();
        if (in_footprint && p.z() <= b.min.z() + 0.01) top = std::max(top, p.z());
      }
    }
  }
  return top;
}

Envelopes build_envelopes(const std::vector<ObjectPoints>& objects, const context::SemanticContext& context,
                          const Workspace& workspace, const EnvelopeFitter& fitter, const EnvelopeSettings& settings) {
  std::set<std::string> names;
  for (const ObjectPoints& o : objects) {
    check_object(o);
    if (!names.insert(o.name).second) throw std::invalid_argument("build_envelopes: duplicate object name " + o.name);
  }
  Envelopes out;
  for (const ObjectPoints& o : objects) {
    const bool caution = caution_for(context, o.label);
    EnvironmentEnvelope env{o.name, o.label, caution, {}};
    for (const PointSet& part : o.parts) env.members.push_back(fitter.fit(part, settings.environment_margin_m));
    out.environment.push_back(std::move(env));

    for (context::SpatialRelation r : unsafe_relations_for(context, o.label)) {
      SemanticEnvelope sem{o.name, o.label, r, caution, {}};
      const double support_z = support_top_below(o, objects, workspace);
      for (const PointSet& member : relation_point_sets(r, o.parts, workspace, support_z, settings.relations)) {
        sem.members.push_back(fitter.fit(member, settings.semantic_margin_m));
      }
      out.semantic.push_back(std::move(sem));
    }
  }
  return out;
}

}  // namespace semsafe::envelopes
