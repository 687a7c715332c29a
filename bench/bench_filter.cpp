// Benchmark of one safety-filter step in scenes/laptop_books.json (ground-truth envelopes from the
// scene's sampled part surfaces) holding a cup of water (laptop: above + around with caution,
// constrained rotation). States and commands are recorded first along a filtered trajectory that
// drives the TCP at the laptop column, the books and the table; each benchmark iteration then
// certifies the next recorded (q, u_cmd). Counters: candidate rows offered by the barriers, rows
// kept in the QP, QP iterations and sampling re-solves per step (means over the iterations).
#include <benchmark/benchmark.h>

#include <vector>

#include "envelopes/bounding_fitter.h"
#include "envelopes/build_envelopes.h"
#include "filter/diff_ik.h"
#include "filter/safety_filter.h"
#include "filter/semantic_adapter.h"
#include "sim/held_object.h"
#include "sim/scene.h"

namespace {

using namespace semsafe;

std::vector<envelopes::ObjectPoints> scene_objects(const sim::SceneDescription& scene) {
  std::vector<envelopes::ObjectPoints> out;
  for (const sim::SceneObject& o : scene.objects) {
    envelopes::ObjectPoints p{o.name, o.label, o.is_support, {}};
    for (const sim::Primitive& part : o.parts) p.parts.push_back(part.sample_surface(0.01));
    out.push_back(std::move(p));
  }
  return out;
}

filter::HeldObject held_cup() {
  std::vector<filter::HeldPartBox> boxes;
  for (const sim::Primitive& part : sim::load_held_object("cup of water").parts) {
    Eigen::Vector3d lo, hi;
    part.bounding_box(lo, hi);
    boxes.push_back({0.5 * (lo + hi), 0.5 * (hi - lo), Eigen::Matrix3d::Identity()});
  }
  return filter::make_held_object("cup of water", boxes);
}

context::SemanticContext cup_context() {
  context::SemanticContext c;
  c.held = "cup of water";
  c.unsafe_relations = {{"laptop", context::SpatialRelation::kAbove}, {"laptop", context::SpatialRelation::kAround}};
  c.caution = {{"laptop", true}};
  c.rotation = context::Rotation::kConstrained;
  return c;
}

struct Fixture {
  filter::FilterSettings settings;
  std::unique_ptr<filter::SafetyFilter> filter;
  std::vector<filter::Vector7d> q, u_cmd;
  filter::Vector7d start;

  Fixture() {
    const sim::SceneDescription scene = sim::load_scene("laptop_books");
    const envelopes::Workspace ws{scene.workspace.min, scene.workspace.max};
    const envelopes::Envelopes env =
        envelopes::build_envelopes(scene_objects(scene), cup_context(), ws, envelopes::BoundingSuperquadricFitter());
    filter = std::make_unique<filter::SafetyFilter>(settings, filter::make_filter_scene(env, cup_context(), settings, held_cup()));
    start = Eigen::Map<const filter::Vector7d>(fr3::kReady.data());
    start[0] = 0.33;
    record_trajectory();
  }

  void record_trajectory() {
    filter::DiffIk ik;
    filter::Fr3Kinematics kin;
    const Eigen::Vector3d targets[] = {{0.5, -0.2, 0.45}, {0.5, 0.25, 0.05}, {0.35, 0.0, -0.1}, {0.6, 0.4, 0.6}};
    filter::Vector7d qk = start;
    filter->capture_desired_rotation(qk);
    for (int k = 0; k < 720; ++k) {
      kin.update(qk);
      filter::Vector6d twist = filter::Vector6d::Zero();
      twist.head<3>() = 0.3 * (targets[(k / 180) % 4] - kin.origin(filter::kFrameTcp)).normalized();
      twist[3] = 0.4;   // and a rotation the cup must not follow
      const filter::Vector7d u = ik.solve(qk, twist);
      q.push_back(qk);
      u_cmd.push_back(u);
      qk += filter->certify(qk, u).u_cert * settings.dt_s;
    }
    filter->reset();
  }
};

void BM_FilterStep(benchmark::State& state) {
  static Fixture f;
  filter::FilterResult result = f.filter->make_result();
  std::size_t i = 0;
  double candidates = 0, rows = 0, iterations = 0, corrections = 0;
  for (auto _ : state) {
    f.filter->certify(f.q[i], f.u_cmd[i], result);
    benchmark::DoNotOptimize(result.u_cert.data());
    candidates += result.num_candidates;
    rows += static_cast<double>(result.rows.size());
    iterations += result.qp_iterations;
    corrections += result.sampling_corrections;
    i = (i + 1) % f.q.size();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["candidate_rows"] = candidates / n;
  state.counters["qp_rows"] = rows / n;
  state.counters["qp_iterations"] = iterations / n;
  state.counters["corrections"] = corrections / n;
  state.counters["max_rows"] = f.filter->max_rows();
}
BENCHMARK(BM_FilterStep)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
