// Values between Python and the runner: JSON documents as Python objects, and
// a Python value as `--set` takes it.
#pragma once

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <railopt/runner/study/study_file.h>

namespace railopt::python {

// null -> None, numbers -> int/float, objects -> dict (in the document's order);
// in a "metrics" object null (an absent metric) -> NaN.
pybind11::object ToPython(const nlohmann::json& value);

// {"control.cv": 9000.0, "control.law": "local", "track.speed": "60 mph"}: a
// number in the key's unit, a bool, or a string (a choice, a path or
// "NUMBER UNIT"). Anything else is a UserError naming the key.
std::vector<runner::Assignment> Assignments(const pybind11::dict& design, const char* origin);

}  // namespace railopt::python
