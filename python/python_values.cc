#include "python_values.h"

#include <limits>

#include <railopt/core/error.h>

namespace py = pybind11;

namespace railopt::python {
namespace {

// A "metrics" object: null there is an absent metric, NaN as evaluate() gives it.
py::dict MetricsToPython(const nlohmann::json& metrics) {
  py::dict dict;
  for (const auto& [key, item] : metrics.items()) {
    dict[py::str(key)] =
        item.is_null() ? py::float_(std::numeric_limits<double>::quiet_NaN()) : ToPython(item);
  }
  return dict;
}

}  // namespace

py::object ToPython(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(value.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(value.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& item : value) list.append(ToPython(item));
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [key, item] : value.items()) {
        dict[py::str(key)] =
            key == "metrics" && item.is_object() ? MetricsToPython(item) : ToPython(item);
      }
      return dict;
    }
    default:
      return py::none();
  }
}

std::vector<runner::Assignment> Assignments(const py::dict& design, const char* origin) {
  std::vector<runner::Assignment> assignments;
  const SourceLocation where{origin, 0};
  for (const auto& [key_object, value] : design) {
    const auto key = py::cast<std::string>(py::str(key_object));
    // bool before int: Python's True is an int.
    if (py::isinstance<py::bool_>(value)) {
      assignments.push_back({key, value.cast<bool>(), where});
    } else if (py::isinstance<py::int_>(value)) {
      assignments.push_back({key, value.cast<std::int64_t>(), where});
    } else if (py::isinstance<py::str>(value)) {
      assignments.push_back({key, value.cast<std::string>(), where});
    } else if (py::hasattr(value, "__float__")) {  // float, numpy.float64, numpy.int64
      assignments.push_back({key, value.cast<double>(), where});
    } else {
      throw UserError(where, key,
                      "expected a number, a bool or a string, got a " +
                          py::cast<std::string>(py::str(value.get_type().attr("__name__"))));
    }
  }
  return assignments;
}

}  // namespace railopt::python
