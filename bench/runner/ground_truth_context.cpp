#include "bench/runner/ground_truth_context.h"

#include <stdexcept>

#include "llm/synth/evaluation.h"

namespace semsafe::runner {

std::string default_cases_path() { return llm::data_dir() + "/llm/data/constraints.jsonl"; }

context::SemanticContext ground_truth_context(const std::string& cases_path, const std::string& held,
                                              const std::vector<std::string>& labels) {
  context::SemanticContext c;
  c.held = held;
  if (held.empty() || held == "none") return c;
  const auto cases = llm::load_cases(cases_path);
  for (const auto& label : labels) {
    const llm::PairCase* row = nullptr;
    for (const auto& p : cases.pairs)
      if (p.held == held && p.object == label) row = &p;
    if (!row) throw std::runtime_error(cases_path + ": no ground-truth row for ('" + held + "', '" + label + "')");
    for (int r = 0; r < context::kNumSpatialRelations; ++r) {
      const auto rel = static_cast<context::SpatialRelation>(r);
      if (row->unsafe.test(static_cast<size_t>(r))) c.unsafe_relations.push_back({label, rel, context::Provenance::kUser});
    }
    c.caution.push_back({label, row->caution, context::Provenance::kUser});
  }
  const llm::PoseCase* pose = nullptr;
  for (const auto& p : cases.poses)
    if (p.held == held) pose = &p;
  if (!pose) throw std::runtime_error(cases_path + ": no ground-truth pose row for '" + held + "'");
  c.rotation = pose->constrained ? context::Rotation::kConstrained : context::Rotation::kFree;
  c.rotation_provenance = context::Provenance::kUser;
  return c;
}

}  // namespace semsafe::runner
