// The _semsafe extension module: the safety filter, constraint synthesis and the steppable
// simulated episode (facades in bench/runner/filter_session.h and sim_session.h) for Python. The
// package semsafe (src/python/semsafe) re-exports it. The project's one-line errors become Python
// exceptions: bad input (a file, a field, an argument) ValueError, anything else RuntimeError.
#include <pybind11/pybind11.h>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <stdexcept>

#include "filter/filter_settings.h"
#include "llm/context/semantic_context.h"
#include "llm/synth/chat_client.h"
#include "llm/synth/evaluation.h"
#include "llm/synth/knowledge_base.h"
#include "perception/dataset_reader.h"
#include "perception/map_io.h"
#include "robot/backend_config.h"
#include "sim/scene.h"

namespace py = pybind11;

namespace semsafe::python {
void bind_filter(py::module_& m);
void bind_sim(py::module_& m);
}  // namespace semsafe::python

namespace {

// The project's error types that mean "this input is wrong": a file, a field or an argument.
void translate_errors() {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception&) {   // already a Python exception type: pybind11's own translator
      throw;
    } catch (const py::error_already_set&) {
      throw;
    } catch (const semsafe::robot::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const semsafe::llm::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const semsafe::sim::SceneError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const semsafe::filter::SettingsError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const semsafe::context::ContextError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const semsafe::llm::EvalError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const semsafe::llm::KnowledgeBaseError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const semsafe::perception::MapIoError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const semsafe::perception::DatasetError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::exception& e) {   // I/O, a model server, an episode that failed
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
}

// The LLM client's warnings go to stderr, as the CLI's do: stdout is the caller's.
void logs_to_stderr() {
  auto logger = std::make_shared<spdlog::logger>("semsafe", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  logger->set_level(spdlog::default_logger()->level());
  spdlog::set_default_logger(logger);
}

}  // namespace

PYBIND11_MODULE(_semsafe, m) {
  m.doc() = "semsafe: the semantic CBF safety filter, constraint synthesis and the simulated FR3";
  translate_errors();
  logs_to_stderr();
  semsafe::python::bind_filter(m);
  semsafe::python::bind_sim(m);
}
