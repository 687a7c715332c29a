// The true semantic context of a scene for a held object, from the repository's labelled dataset
// (llm/data/constraints.jsonl): what the benchmark counts semantic violations against, and the
// context `semsafe run` uses when no context file is given.
#pragma once

#include <string>
#include <vector>

#include "llm/context/semantic_context.h"

namespace semsafe::runner {

std::string default_cases_path();   // $SEMSAFE_DATA_DIR/llm/data/constraints.jsonl

// One unsafe-relation / caution entry per scene label from the dataset's (held, label) rows, the
// rotation from its pose row. "none" (empty-handed) has no semantic constraints. A label or held
// object the dataset does not cover is an error naming it (the ground truth must be complete).
context::SemanticContext ground_truth_context(const std::string& cases_path, const std::string& held,
                                              const std::vector<std::string>& scene_labels);

}  // namespace semsafe::runner
