// semsafe.Sim: argument conversion and the observation / info dicts only; the episode is
// runner::SimSession (bench/runner/sim_session.h).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <memory>

#include "bench/runner/sim_session.h"
#include "convert.h"

namespace semsafe::python {
namespace {

using runner::SimSession;

std::optional<std::uint64_t> seed_of(const py::handle& seed) {
  const auto s = optional_whole(seed, "seed", 0, std::numeric_limits<long long>::max());
  return s ? std::optional<std::uint64_t>(static_cast<std::uint64_t>(*s)) : std::nullopt;
}

py::dict observation_dict(const runner::SimObservation& o) {
  py::dict d;
  d["step"] = o.step;
  d["t"] = o.t_s;
  d["q"] = to_numpy(o.q);
  d["dq"] = to_numpy(o.dq);
  d["tcp"] = to_numpy(o.tcp);
  d["tcp_quat"] = to_numpy(Eigen::VectorXd(Eigen::Vector4d(o.tcp_quat.w(), o.tcp_quat.x(), o.tcp_quat.y(), o.tcp_quat.z())));
  d["h"] = to_numpy(o.h);
  return d;
}

py::dict info_dict(const SimSession& s) {
  const runner::SimStepInfo& i = s.info();
  py::dict d;
  d["status"] = std::string(loop::to_string(i.status));
  d["reason"] = i.reason;
  d["violations"] = s.observation().violations.kinds();
  d["u_cmd"] = to_numpy(i.u_cmd);
  d["u_sent"] = to_numpy(i.u_sent);
  d["slack"] = to_numpy(std::vector<double>{i.slack_sem, i.slack_env});
  d["compute_us"] = i.compute_us;
  d["steps"] = s.steps_done();
  d["done"] = s.done();
  return d;
}

py::tuple obs_info(const SimSession& s) { return py::make_tuple(observation_dict(s.observation()), info_dict(s)); }

std::unique_ptr<SimSession> make_sim(const std::string& scene, const std::string& held, const std::string& filter,
                                     const py::object& seed, const py::object& steps, bool monitor,
                                     const py::object& config, const py::object& context, const py::object& cases_dir) {
  runner::SimArguments a;
  a.scene = scene;
  a.held = held;
  a.filter = filter;
  a.seed = seed_of(seed).value_or(a.seed);
  a.monitor = monitor;
  // At most 24 h at 45 Hz, as a run configuration's episode "steps".
  if (const auto n = optional_whole(steps, "steps", 1, 24 * 3600 * 45)) a.steps = static_cast<int>(*n);
  if (py::isinstance<py::dict>(config)) a.config = to_json(config, "config");
  else a.config_path = text_or_empty(config, "config");
  a.context = context_argument(context);
  a.cases_dir = text_or_empty(cases_dir, "cases_dir");
  runner::SimSetup setup = runner::sim_setup(a);
  py::gil_scoped_release release;   // a scan or a synthesis can take seconds
  return std::make_unique<SimSession>(std::move(setup));
}

py::tuple reset(SimSession& s, const py::object& seed) {
  const std::optional<std::uint64_t> sd = seed_of(seed);
  {
    py::gil_scoped_release release;
    s.reset(sd);
  }
  return obs_info(s);
}

py::tuple step(SimSession& s, const py::handle& twist) {
  const Eigen::VectorXd v = to_vector(twist, 6, "twist");
  loop::Twist t;
  t.linear = v.head<3>();
  t.angular = v.tail<3>();
  {
    py::gil_scoped_release release;
    s.step(t);
  }
  return obs_info(s);
}

py::tuple step_joint_velocity(SimSession& s, const py::handle& dq) {
  const filter::Vector7d v = to_vector(dq, 7, "dq");
  {
    py::gil_scoped_release release;
    s.step_joint_velocity(v);
  }
  return obs_info(s);
}

py::dict objects(const SimSession& s) {
  py::dict d;
  for (const auto& o : s.scene().objects) {
    py::dict e;
    e["label"] = o.label;
    e["position"] = to_numpy(Eigen::VectorXd(o.pose.translation()));
    e["support"] = o.is_support;
    d[py::str(o.name)] = e;
  }
  return d;
}

py::dict timing(const SimSession& s) {
  const loop::LoopTiming t = s.timing();
  py::dict d;
  d["control_period_s"] = t.control_period_s;
  d["steps"] = t.steps;
  d["late_steps"] = t.late_steps;
  d["missed_deadlines"] = t.missed_deadlines;
  d["compute_us_p50"] = t.compute_us_p50;
  d["compute_us_p99"] = t.compute_us_p99;
  d["compute_us_max"] = t.compute_us_max;
  return d;
}

}  // namespace

void bind_sim(py::module_& m) {
  py::class_<SimSession>(m, "Sim",
                         "The simulated FR3 in a scene, driven one command at a time through diff IK and the filter.")
      .def(py::init(&make_sim), py::arg("scene") = "laptop_books", py::arg("held") = "cup of water",
           py::arg("filter") = "semantic", py::kw_only(), py::arg("seed") = 1, py::arg("steps") = py::none(),
           py::arg("monitor") = false, py::arg("config") = py::none(), py::arg("context") = py::none(),
           py::arg("cases_dir") = py::none())
      .def("reset", &reset, py::arg("seed") = py::none(),
           "Start an episode (rebuilt with this seed, or the last one); returns (obs, info).")
      .def("step", &step, py::arg("twist"),
           "One control step with a TCP twist (6,): linear m/s then angular rad/s, world frame; returns (obs, info).")
      .def("step_joint_velocity", &step_joint_velocity, py::arg("dq"),
           "One control step with joint velocities (7,) rad/s; returns (obs, info).")
      .def_property_readonly("done", &SimSession::done)
      .def_property_readonly("steps_done", &SimSession::steps_done)
      .def_property_readonly("episode_steps", &SimSession::episode_steps)
      .def_property_readonly("seed", &SimSession::seed)
      .def_property_readonly("control_period_s", &SimSession::control_period_s)
      .def_property_readonly("group_names", &SimSession::group_names)
      .def_property_readonly("objects", &objects, "scene objects: name -> {label, position (3,), support}")
      .def_property_readonly("warnings", &SimSession::warnings)
      .def_property_readonly("context", [](const SimSession& s) { return to_python(context::to_json(s.context())); })
      .def_property_readonly("violation_counts", [](const SimSession& s) { return to_python(s.violation_counts().to_json()); },
                             "violating states of this episode's steps, by kind")
      .def_property_readonly("timing", &timing);
}

}  // namespace semsafe::python
