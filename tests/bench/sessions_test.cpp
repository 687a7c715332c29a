// The facades outside programs hold (bench/runner/filter_session.h, sim_session.h), as C++ callers
// see them: a filter certifies free commands unchanged and refuses non-finite input without
// losing its state; a caller's context is matched to the scene like a --context file; a Sim
// episode is a function of its seed and its commands.
#include "bench/runner/filter_session.h"
#include "bench/runner/sim_session.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "core/fr3_spec.h"
#include "sim/scene.h"

namespace semsafe::runner {
namespace {

filter::Vector7d ready() { return Eigen::Map<const filter::Vector7d>(fr3::kReady.data()); }

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(FilterSession, CertifiesAFreeCommandUnchanged) {
  FilterSession f(FilterSpec{});   // laptop_books, a cup of water, the labelled dataset's context
  const Certification zero = f.certify(ready(), filter::Vector7d::Zero());
  EXPECT_EQ(zero.status, filter::FilterStatus::kCertified);
  EXPECT_LT(zero.u_cert.lpNorm<Eigen::Infinity>(), 1e-12);   // the QP's round-off, nothing more
  EXPECT_EQ(zero.slack_sem + zero.slack_env, 0.0);
  EXPECT_EQ(zero.group_h.size(), f.group_names().size());
  EXPECT_EQ(f.evaluate(ready()).size(), f.group_names().size());
}

TEST(FilterSession, RefusesNonFiniteInputAndStaysUsable) {
  FilterSession f(FilterSpec{});
  filter::Vector7d bad = ready();
  bad[3] = std::nan("");
  EXPECT_EQ(message_of([&] { f.certify(bad, filter::Vector7d::Zero()); }), "q: must be 7 finite numbers");
  EXPECT_THROW(f.certify(ready(), bad), std::invalid_argument);
  EXPECT_THROW(f.evaluate(bad), std::invalid_argument);
  EXPECT_EQ(f.certify(ready(), filter::Vector7d::Zero()).status, filter::FilterStatus::kCertified);
  EXPECT_EQ(f.safe_stops(), 0);
}

TEST(FilterSession, DefaultContextIsTheLabelledDatasets) {
  FilterSession f(FilterSpec{});
  EXPECT_TRUE(f.context().is_unsafe("laptop", context::SpatialRelation::kAbove));
  EXPECT_TRUE(f.warnings().empty());
  EXPECT_EQ(f.environment_envelopes(), 3);
}

TEST(SessionCaseInputs, CallersContextIsMatchedToTheScene) {
  FilterSpec spec;
  apply_context_argument(R"({"held": "cup of water", "unsafe_relations": [{"object": "laptop", "relation": "above"}]})",
                         spec);
  EXPECT_EQ(spec.context_where, "context (JSON text)");
  const CaseInputs in = session_case_inputs(sim::load_scene("laptop_books"), spec);
  EXPECT_EQ(in.context_defaults, 2);   // books and table: the warned conservative default
  ASSERT_EQ(in.warnings.size(), 2u);
  EXPECT_NE(in.warnings[0].find("context (JSON text): no entry for scene object"), std::string::npos);
  EXPECT_FALSE(in.envelopes.semantic.empty());
}

TEST(SessionCaseInputs, AContextForAnotherHeldObjectIsAContextError) {
  FilterSpec spec;
  apply_context_argument(R"({"held": "knife", "unsafe_relations": [{"object": "laptop", "relation": "above"}]})", spec);
  EXPECT_THROW(session_case_inputs(sim::load_scene("laptop_books"), spec), context::ContextError);
}

TEST(ContextArgument, NamesTheSourceOrIsAPathOrJsonText) {
  FilterSpec spec;
  apply_context_argument("synthesised", spec);
  EXPECT_EQ(spec.pipeline.context, ContextSource::kSynthesised);
  EXPECT_FALSE(spec.context);
  EXPECT_EQ(message_of([] { parse_context_argument("  {\"held\": "); }).rfind("context (JSON text): not valid JSON", 0), 0u);
  EXPECT_EQ(message_of([] { parse_context_argument("/no/such.json"); }).rfind("/no/such.json: ", 0), 0u);
}

TEST(SynthesizeContext, OfflineAsTheCli) {
  SynthesisSpec s;
  s.held = "cup of water";
  s.labels = {"laptop", "books"};
  const context::SemanticContext c = context::context_from_json(synthesize_context(s));
  EXPECT_TRUE(c.is_unsafe("laptop", context::SpatialRelation::kAbove));
  s.held = "";
  EXPECT_THROW(synthesize_context(s), std::invalid_argument);
}

SimSetup short_episode(int steps) {
  SimArguments a;
  a.steps = steps;
  return sim_setup(a);
}

TEST(SimSession, SameSeedAndCommandsGiveTheSameTrajectory) {
  SimSession sim(short_episode(20));
  loop::Twist t;
  t.linear = Eigen::Vector3d(0.1, -0.15, -0.1);
  auto run = [&] {
    sim.reset(5);
    while (!sim.done()) sim.step(t);
    return sim.observation().q;
  };
  const filter::Vector7d first = run();
  const filter::Vector7d second = run();
  EXPECT_EQ(first, second);
  EXPECT_NE(first, ready());
  EXPECT_EQ(sim.observation().h.size(), sim.group_names().size());
  EXPECT_EQ(sim.violation_counts().steps, 20);
}

TEST(SimSession, EndsAfterItsStepsUntilReset) {
  SimSession sim(short_episode(2));
  sim.step(loop::Twist{});
  sim.step(loop::Twist{});
  EXPECT_TRUE(sim.done());
  EXPECT_THROW(sim.step(loop::Twist{}), std::logic_error);
  sim.reset();
  EXPECT_EQ(sim.steps_done(), 0);
  loop::Twist nan;
  nan.angular.x() = std::nan("");
  EXPECT_THROW(sim.step(nan), std::invalid_argument);
  EXPECT_EQ(sim.steps_done(), 0);
}

}  // namespace
}  // namespace semsafe::runner
