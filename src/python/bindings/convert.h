// Conversions at the Python boundary of the bindings: numpy arrays to fixed-size Eigen vectors
// (with a ValueError naming the argument and the shape it got), Eigen vectors to numpy arrays, and
// Python objects to JSON and back through Python's own json module (so a dict, a list or a number
// crosses exactly as json.dumps writes it).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace semsafe::python {

namespace py = pybind11;

// A 1-D array of n numbers as a vector; anything else (another shape, strings) is a ValueError
// "<name>: expected an array of n numbers, got shape (a, b)". Finiteness is the facades' to check.
Eigen::VectorXd to_vector(const py::handle& value, int n, const char* name);

py::array_t<double> to_numpy(const double* data, std::size_t n);
inline py::array_t<double> to_numpy(const Eigen::VectorXd& v) { return to_numpy(v.data(), v.size()); }
inline py::array_t<double> to_numpy(const std::vector<double>& v) { return to_numpy(v.data(), v.size()); }

// json.dumps(value) parsed strictly (no NaN, no key twice, at most 64 levels deep); a ValueError
// naming `where` otherwise.
nlohmann::json to_json(const py::handle& value, const std::string& where);
py::object to_python(const nlohmann::json& j);

// None as nullopt; a Python int in [lo, hi] as itself; anything else (a float, an int out of range)
// a ValueError "<name>: must be a whole number in [lo, hi]".
std::optional<long long> optional_whole(const py::handle& value, const char* name, long long lo, long long hi);

// None as "", a str as itself (a path or a name); anything else a ValueError naming the argument.
std::string text_or_empty(const py::handle& value, const char* name);
// A context argument: None (""), a dict (a context, as JSON text), or a str (a source name, a
// path or JSON text: runner::apply_context_argument reads it).
std::string context_argument(const py::handle& context);

}  // namespace semsafe::python
