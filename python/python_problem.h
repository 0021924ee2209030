// railopt._railopt._Problem: a design study as an optimization problem
// (include/railopt/runner/design/study_problem.h), for railopt.Problem (docs/python.md).
#pragma once

#include <pybind11/pybind11.h>

namespace railopt::python {

void DefineProblem(pybind11::module_& m);

}  // namespace railopt::python
