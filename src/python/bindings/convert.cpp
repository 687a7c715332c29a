#include "convert.h"

#include <sstream>

#include "core/key_check.h"

namespace semsafe::python {

Eigen::VectorXd to_vector(const py::handle& value, int n, const char* name) {
  // ensure() converts lists and other dtypes, and returns a null array (error cleared) when it cannot.
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) {
    throw py::value_error(std::string(name) + ": expected an array of " + std::to_string(n) + " numbers, got " +
                          std::string(py::str(py::type::of(value).attr("__name__"))));
  }
  if (a.ndim() != 1 || a.shape(0) != n) {
    std::ostringstream shape;
    shape << "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape << (d ? ", " : "") << a.shape(d);
    shape << (a.ndim() == 1 ? ",)" : ")");
    throw py::value_error(std::string(name) + ": expected an array of " + std::to_string(n) + " numbers, got shape " +
                          shape.str());
  }
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

py::array_t<double> to_numpy(const double* data, std::size_t n) {
  py::array_t<double> out(static_cast<py::ssize_t>(n));
  std::copy(data, data + n, out.mutable_data());
  return out;
}

nlohmann::json to_json(const py::handle& value, const std::string& where) {
  std::string text;
  try {
    text = py::module_::import("json").attr("dumps")(value, py::arg("allow_nan") = false).cast<std::string>();
  } catch (const py::error_already_set& e) {
    throw py::value_error(where + ": not representable as JSON (" + core::one_line(e.what(), 200) + ")");
  }
  nlohmann::json j;
  try {
    j = core::parse_json_strict(text);
  } catch (const std::exception& e) {
    throw py::value_error(where + ": not valid JSON (" + core::one_line(e.what(), 200) + ")");
  }
  if (core::json_depth(j) > core::kMaxJsonDepth)
    throw py::value_error(where + ": nested more than " + std::to_string(core::kMaxJsonDepth) + " levels deep");
  return j;
}

py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

std::optional<long long> optional_whole(const py::handle& value, const char* name, long long lo, long long hi) {
  if (value.is_none()) return std::nullopt;
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  // Python ints and numpy integers (anything with __index__), but not True / False.
  if (py::isinstance<py::bool_>(value) || !PyIndex_Check(value.ptr()))
    throw py::value_error(std::string(name) + ": must be a whole number in " + range);
  const auto whole = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
  if (!whole) throw py::error_already_set();
  // Compared as Python ints: a C++ cast of 10**30 would overflow.
  if (whole < py::int_(lo) || whole > py::int_(hi))
    throw py::value_error(std::string(name) + ": must be a whole number in " + range);
  return whole.cast<long long>();
}

std::string text_or_empty(const py::handle& value, const char* name) {
  if (value.is_none()) return "";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance(value, py::module_::import("os").attr("PathLike"))) return py::str(value).cast<std::string>();
  throw py::value_error(std::string(name) + ": expected a string, got " +
                        std::string(py::str(py::type::of(value).attr("__name__"))));
}

std::string context_argument(const py::handle& context) {
  if (py::isinstance<py::dict>(context)) return to_json(context, "context").dump();
  return text_or_empty(context, "context");
}

}  // namespace semsafe::python
