// The bench tests' short closed-loop runs: one benchmark over a spec given as JSON text, in a
// temporary folder, on two threads with no progress or plots, its report read back when it ran.
#pragma once

#include <nlohmann/json.hpp>

#include <memory>
#include <string>

#include "bench/runner/batch.h"
#include "bench/runner/benchmarks.h"
#include "core/io.h"
#include "support/test_data.h"

namespace semsafe::runner {

struct ShortBench {
  test::TempDir dir;
  BenchOutcome outcome;
  nlohmann::json report;   // DIR/<report file>; null when the run failed
};

using BenchRun = BenchOutcome (*)(const BatchSpec&, const BenchOptions&);

inline std::unique_ptr<ShortBench> run_short_bench(BenchRun run, const std::string& spec_json,
                                                   const std::string& report_file) {
  auto b = std::make_unique<ShortBench>();
  BenchOptions o;
  o.out_dir = b->dir.path();
  o.batch.jobs = 2;
  o.batch.progress = false;
  o.plots = false;
  b->outcome = run(parse_batch_spec(nlohmann::json::parse(spec_json), report_file + " test"), o);
  if (b->outcome.status == 0) b->report = nlohmann::json::parse(core::read_text_file(b->dir.file(report_file)));
  return b;
}

}  // namespace semsafe::runner
