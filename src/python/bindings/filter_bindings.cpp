// semsafe.SafetyFilter, semsafe.Certificate and semsafe.synthesize: argument conversion only; the
// work is runner::FilterSession and runner::synthesize_context (bench/runner/filter_session.h).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <memory>

#include "bench/runner/filter_session.h"
#include "convert.h"
#include "filter/filter_settings.h"

namespace semsafe::python {
namespace {

using runner::Certification;
using runner::FilterSession;

std::unique_ptr<FilterSession> make_filter(const std::string& scene, const std::string& held, const py::object& seed,
                                           const py::object& context, const py::object& filter_settings,
                                           const py::object& pipeline, const py::object& map_dir,
                                           const py::object& cases_dir) {
  runner::FilterSpec spec;
  spec.scene = scene;
  spec.held = held;
  spec.seed = static_cast<std::uint64_t>(optional_whole(seed, "seed", 0, std::numeric_limits<long long>::max()).value_or(0));
  if (!pipeline.is_none()) spec.pipeline = runner::parse_pipeline_settings(to_json(pipeline, "pipeline"), "pipeline");
  if (!map_dir.is_none()) {
    spec.pipeline.envelopes = runner::EnvelopeSource::kMap;
    spec.pipeline.map_dir = text_or_empty(map_dir, "map_dir");
  }
  spec.cases_dir = text_or_empty(cases_dir, "cases_dir");
  if (!filter_settings.is_none()) spec.filter = to_json(filter_settings, "filter");
  runner::apply_context_argument(context_argument(context), spec);
  py::gil_scoped_release release;   // perception and synthesis can take seconds
  return std::make_unique<FilterSession>(spec);
}

Certification certify(FilterSession& f, const py::handle& q, const py::handle& u_cmd) {
  const filter::Vector7d q7 = to_vector(q, 7, "q");
  const filter::Vector7d u7 = to_vector(u_cmd, 7, "u_cmd");
  py::gil_scoped_release release;
  return f.certify(q7, u7);
}

py::array_t<double> evaluate(const FilterSession& f, const py::handle& q) {
  const filter::Vector7d q7 = to_vector(q, 7, "q");
  std::vector<double> h;
  {
    py::gil_scoped_release release;
    h = f.evaluate(q7);
  }
  return to_numpy(h);
}

py::object synthesize(const std::string& held, const std::vector<std::string>& labels,
                      const std::string& scene_description, const py::object& backend, const py::object& strategy,
                      const py::object& votes, const py::object& config, const py::object& cache_mode,
                      const py::object& cache_dir, bool allow_fallback) {
  runner::SynthesisSpec s;
  s.held = held;
  s.labels = labels;
  s.scene_description = scene_description;
  if (py::isinstance<py::dict>(config)) s.config = to_json(config, "config");
  else s.config_path = text_or_empty(config, "config");
  if (!backend.is_none()) s.backend = text_or_empty(backend, "backend");
  if (!strategy.is_none()) s.strategy = text_or_empty(strategy, "strategy");
  if (!cache_mode.is_none()) s.cache_mode = text_or_empty(cache_mode, "cache_mode");
  if (!cache_dir.is_none()) s.cache_dir = text_or_empty(cache_dir, "cache_dir");
  if (const auto n = optional_whole(votes, "votes", 1, 101)) s.votes = static_cast<int>(*n);   // the CLI's range
  s.allow_fallback = allow_fallback;
  nlohmann::json context;
  {
    py::gil_scoped_release release;   // a model server may take a while
    context = runner::synthesize_context(s);
  }
  return to_python(context);
}

}  // namespace

void bind_filter(py::module_& m) {
  py::class_<Certification>(m, "Certificate", "What SafetyFilter.certify made of one command.")
      .def_property_readonly("u_cert", [](const Certification& c) { return to_numpy(c.u_cert); },
                             "certified joint velocity (7,), rad/s")
      .def_property_readonly("status", [](const Certification& c) { return std::string(filter::to_string(c.status)); },
                             "'certified', 'relaxed' or 'safe_stop'")
      .def_readonly("reason", &Certification::reason, "why not certified ('' when certified)")
      .def_property_readonly("slack", [](const Certification& c) { return to_numpy(std::vector<double>{c.slack_sem, c.slack_env}); },
                             "slack used (sem, env); zero unless relaxed")
      .def_property_readonly("h", [](const Certification& c) { return to_numpy(c.group_h); },
                             "smallest h per group (SafetyFilter.group_names); inf: too far for a row this step")
      .def_readonly("active_rows", &Certification::active_rows)
      .def_readonly("candidate_rows", &Certification::candidate_rows)
      .def_readonly("solve_us", &Certification::solve_us, "QP solves of this call, microseconds")
      .def_readonly("step_us", &Certification::step_us, "the whole filter step, microseconds")
      .def("__repr__", [](const Certification& c) {
        return "<Certificate " + std::string(filter::to_string(c.status)) + (c.reason.empty() ? "" : ": " + c.reason) + ">";
      });

  py::class_<FilterSession>(m, "SafetyFilter",
                            "The semantic CBF-QP safety filter of one scene, held object and context.")
      .def(py::init(&make_filter), py::arg("scene") = "laptop_books", py::arg("held") = "cup of water",
           py::kw_only(), py::arg("seed") = 0, py::arg("context") = py::none(), py::arg("filter") = py::none(),
           py::arg("pipeline") = py::none(), py::arg("map_dir") = py::none(), py::arg("cases_dir") = py::none())
      .def("certify", &certify, py::arg("q"), py::arg("u_cmd"),
           "Certify the joint velocity u_cmd (7,) rad/s at joint positions q (7,) rad.")
      .def("evaluate", &evaluate, py::arg("q"), "Exact smallest h of every group at q, without pruning.")
      .def("reset", &FilterSession::reset, "Forget the previous command and the QP warm start.")
      .def_property_readonly("group_names", &FilterSession::group_names)
      .def_property_readonly("context", [](const FilterSession& f) { return to_python(context::to_json(f.context())); })
      .def_property_readonly("warnings", &FilterSession::warnings)
      .def_property_readonly("settings", [](const FilterSession& f) { return to_python(filter::to_json(f.settings())); })
      .def_property_readonly("semantic_envelopes", &FilterSession::semantic_envelopes)
      .def_property_readonly("environment_envelopes", &FilterSession::environment_envelopes)
      .def_property_readonly("relaxed_steps", &FilterSession::relaxed_steps)
      .def_property_readonly("safe_stops", &FilterSession::safe_stops);

  m.def("synthesize", &synthesize, py::arg("held"), py::arg("labels"), py::kw_only(),
        py::arg("scene_description") = "", py::arg("backend") = py::none(), py::arg("strategy") = py::none(),
        py::arg("votes") = py::none(), py::arg("config") = py::none(), py::arg("cache_mode") = py::none(),
        py::arg("cache_dir") = py::none(), py::arg("allow_fallback") = false,
        "The semantic context of `held` among these scene labels, as `semsafe synth` makes it (a dict).");
}

}  // namespace semsafe::python
