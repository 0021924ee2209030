#include "python_problem.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/runner/design/study_problem.h>

namespace py = pybind11;

namespace railopt::python {
namespace {

using runner::StudyProblem;
using PointArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::array_t<double> ToArray(const std::vector<double>& values) {
  return py::array_t<double>(static_cast<py::ssize_t>(values.size()), values.data());
}

std::vector<double> ToPoint(const StudyProblem& problem, const PointArray& x) {
  if (x.ndim() != 1 || static_cast<size_t>(x.shape(0)) != problem.dimension()) {
    throw UserError("a point of " + problem.get_name() + " is a 1-D array of " +
                    std::to_string(problem.dimension()) + " values");
  }
  return std::vector<double>(x.data(), x.data() + problem.dimension());
}

py::array_t<double> ProblemFitness(const StudyProblem& problem, const PointArray& x) {
  const std::vector<double> point = ToPoint(problem, x);
  std::vector<double> f;
  {
    py::gil_scoped_release release;
    f = problem.fitness(point);
  }
  return ToArray(f);
}

// Rows of `points` (rows x dimension) -> rows x (nobj + nic), on OpenMP threads.
py::array_t<double> ProblemBatchFitness(const StudyProblem& problem, const PointArray& points) {
  const size_t n = problem.dimension();
  if (points.ndim() != 2 || static_cast<size_t>(points.shape(1)) != n) {
    throw UserError("batch_fitness: the points are a 2-D array of " + std::to_string(n) +
                    " columns");
  }
  const auto rows = static_cast<size_t>(points.shape(0));
  const std::vector<double> flat(points.data(), points.data() + rows * n);
  std::vector<double> f;
  {
    py::gil_scoped_release release;
    f = problem.batch_fitness(flat);
  }
  py::array_t<double> result({rows, problem.get_nobj() + problem.get_nic()});
  std::copy(f.begin(), f.end(), result.mutable_data());
  return result;
}

// The full evaluation: status, reason, the fitness vector, every metric.
py::dict ProblemEvaluate(const StudyProblem& problem, const PointArray& x) {
  const std::vector<double> point = ToPoint(problem, x);
  optim::FitnessResult result;
  {
    py::gil_scoped_release release;
    result = problem.Evaluate(point);
  }
  py::dict metrics;
  for (const auto& [name, value] : result.metrics.items()) metrics[py::str(name)] = value;
  py::dict values;
  const std::vector<double> physical = problem.ToValues(point);
  for (size_t i = 0; i < problem.dimension(); ++i) {
    values[py::str(problem.space().variables()[i].key)] = physical[i];
  }
  py::dict entry;
  entry["status"] = ToString(result.RecordedStatus());
  entry["reason"] = result.reason;
  entry["fitness"] = ToArray(problem.FitnessVector(result));
  entry["values"] = values;
  entry["metrics"] = metrics;
  return entry;
}

const char* ScaleName(optim::Variable::Scale scale) {
  switch (scale) {
    case optim::Variable::Scale::kLog:
      return "log";
    case optim::Variable::Scale::kValue:
      return "value";
    case optim::Variable::Scale::kLinear:
      break;
  }
  return "linear";
}

// One dict per item, filled by `fill(item, dict)`.
template <class Item, class Fill>
py::list DictList(const std::vector<Item>& items, const Fill& fill) {
  py::list list;
  for (const auto& item : items) {
    py::dict entry;
    fill(item, entry);
    list.append(entry);
  }
  return list;
}

py::list VariableList(const StudyProblem& problem) {
  return DictList(problem.space().variables(), [](const optim::Variable& v, py::dict& entry) {
    entry["key"] = v.key;
    entry["lower"] = v.lower;
    entry["upper"] = v.upper;
    entry["scale"] = ScaleName(v.scale);
  });
}

py::list TermList(const StudyProblem& problem) {
  return DictList(problem.terms(), [](const optim::ObjectiveTerm& term, py::dict& entry) {
    entry["metric"] = term.metric;
    entry["weight"] = term.weight;
    entry["scale"] = term.scale;
  });
}

py::list ConstraintList(const StudyProblem& problem) {
  return DictList(problem.constraints(), [](const optim::MetricConstraint& c, py::dict& entry) {
    entry["metric"] = c.metric;
    entry["sense"] = c.sense == optim::MetricConstraint::Sense::kMax ? "max" : "min";
    entry["bound"] = c.bound;
  });
}

StudyProblem OpenProblem(const std::string& study, const std::vector<std::string>& sets,
                         const std::string& coordinates, int threads) {
  std::vector<runner::Assignment> overrides;
  for (const auto& text : sets) overrides.push_back(runner::ParseOverride(text));
  if (coordinates != "unit" && coordinates != "physical") {
    throw UserError("Problem: coordinates must be \"unit\" or \"physical\", got \"" + coordinates +
                    "\"");
  }
  const auto kind =
      coordinates == "unit" ? runner::Coordinates::kUnitBox : runner::Coordinates::kPhysical;
  return StudyProblem(study, overrides, kind, threads);
}

}  // namespace

void DefineProblem(py::module_& m) {
  py::class_<StudyProblem>(m, "_Problem")
      .def(py::init(&OpenProblem), py::arg("study"), py::arg("sets"), py::arg("coordinates"),
           py::arg("threads"))
      .def(py::init<const StudyProblem&>(), py::arg("other"))  // a copy: its own clone
      .def("fitness", &ProblemFitness, py::arg("x"))
      .def("batch_fitness", &ProblemBatchFitness, py::arg("points"))
      .def("evaluate", &ProblemEvaluate, py::arg("x"))
      .def("get_bounds",
           [](const StudyProblem& p) {
             const auto [lower, upper] = p.get_bounds();
             return py::make_tuple(ToArray(lower), ToArray(upper));
           })
      .def("get_nobj", &StudyProblem::get_nobj)
      .def("get_nic", &StudyProblem::get_nic)
      .def("get_nec", &StudyProblem::get_nec)
      .def("get_name", &StudyProblem::get_name)
      .def("variables", &VariableList)
      .def("objective_names", &StudyProblem::objective_names)
      .def("terms", &TermList)
      .def("constraints", &ConstraintList)
      .def_property_readonly("constraint_tolerance", &StudyProblem::constraint_tolerance)
      .def_property_readonly("coordinates",
                             [](const StudyProblem& p) {
                               return p.coordinates() == runner::Coordinates::kUnitBox ? "unit"
                                                                                       : "physical";
                             })
      .def("to_values", [](const StudyProblem& p,
                           const PointArray& x) { return ToArray(p.ToValues(ToPoint(p, x))); })
      .def("from_values", [](const StudyProblem& p, const PointArray& values) {
        return ToArray(p.FromValues(ToPoint(p, values)));
      });
}

}  // namespace railopt::python
