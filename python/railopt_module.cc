// The extension module railopt._railopt (docs/python.md). Thin: every call
// goes to the runner, which the CLI calls too, so values, units, errors and
// recordings are the CLI's. Long calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/runner/base/version_info.h>
#include <railopt/runner/design/design_evaluator.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/listings.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/study_command.h>

#include "python_problem.h"
#include "python_values.h"

namespace py = pybind11;

namespace railopt::python {
namespace {

using runner::DesignEvaluator;

// A table as a 2-D float array (rows x columns) and its column names; the
// Python layer makes it a structured array.
py::tuple TableArrays(const Table& table) {
  py::array_t<double> data({table.rows(), table.columns.size()});
  auto view = data.mutable_unchecked<2>();
  for (size_t column = 0; column < table.columns.size(); ++column) {
    for (size_t row = 0; row < table.rows(); ++row) view(row, column) = table.data[column][row];
  }
  return py::make_tuple(table.columns, std::move(data));
}

py::object ValueObject(const ParameterValue& value) {
  if (const auto* real = std::get_if<double>(&value)) return py::float_(*real);
  if (const auto* integer = std::get_if<std::int64_t>(&value)) return py::int_(*integer);
  if (const auto* flag = std::get_if<bool>(&value)) return py::bool_(*flag);
  return py::str(std::get<std::string>(value));
}

// The order of the names' JSON object (nlohmann::json sorts its keys).
std::vector<size_t> JsonOrder(size_t count, const std::function<const std::string&(size_t)>& name) {
  std::vector<size_t> order(count);
  for (size_t i = 0; i < count; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return name(a) < name(b); });
  return order;
}

// One evaluation as a dict: name, model, inputs, metrics, status, reason,
// wall_time_s, as the CLI's JSON case entry has them (runner::ToJson; keys in
// its order, values its values but a non-finite metric NaN, not None), plus
// "tables". Built directly: through a JSON document it cost as much as the
// rest of a one-design call.
py::dict CaseDict(const runner::CaseResult& result) {
  py::dict inputs, metrics;
  const auto& in = result.inputs;
  for (size_t i : JsonOrder(in.size(), [&](size_t k) -> const std::string& { return in[k].first; }))
    inputs[py::str(in[i].first)] = ValueObject(in[i].second);
  const Metrics& m = result.evaluation.metrics;
  for (size_t i : JsonOrder(m.size(), [&](size_t k) -> const std::string& { return m.name(k); }))
    metrics[py::str(m.name(i))] = m.value(i);
  py::dict dict;
  dict["inputs"] = inputs;
  dict["metrics"] = metrics;
  dict["model"] = result.model_name;
  dict["name"] = result.name;
  dict["status"] = ToString(result.evaluation.status);
  dict["wall_time_s"] = result.wall_time_s;
  py::dict tables;
  for (const auto& table : result.evaluation.tables)
    tables[py::str(table.name)] = TableArrays(table);
  dict["tables"] = tables;
  dict["reason"] = result.evaluation.reason;
  return dict;
}

py::dict Evaluate(const DesignEvaluator& model, const py::dict& design, bool tables) {
  const auto assignments = Assignments(design, "<python>");
  runner::CaseResult result;
  {
    py::gil_scoped_release release;
    result = model.Evaluate(assignments, tables);
  }
  return CaseDict(result);
}

using DesignArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

DesignArray CheckedDesigns(const DesignArray& designs, size_t keys) {
  if (designs.ndim() != 2 || static_cast<size_t>(designs.shape(1)) != keys) {
    throw UserError("evaluate_batch: designs must be a 2-D array of one column per key (" +
                    std::to_string(keys) + ")");
  }
  return designs;
}

// (metrics array, statuses, reasons, metric names)
py::tuple EvaluateBatch(const DesignEvaluator& model, const DesignArray& designs,
                        const std::vector<std::string>& keys, int threads,
                        const std::vector<std::string>& metrics) {
  const DesignArray checked = CheckedDesigns(designs, keys.size());
  const auto rows = static_cast<size_t>(checked.shape(0));
  runner::BatchResult result;
  {
    py::gil_scoped_release release;
    result = model.EvaluateBatch(keys, checked.data(), rows, metrics, threads);
  }
  py::array_t<double> values({rows, result.metric_names.size()});
  std::copy(result.values.begin(), result.values.end(), values.mutable_data());
  std::vector<std::string> statuses;
  for (auto status : result.status) statuses.emplace_back(ToString(status));
  return py::make_tuple(std::move(values), statuses, result.reasons, result.metric_names);
}

// The benchmark's reference: the same batch timed inside C++, no Python in
// the loop (bench/python/batch_overhead.py).
double TimeBatchInCpp(const DesignEvaluator& model, const DesignArray& designs,
                      const std::vector<std::string>& keys, int threads) {
  const DesignArray checked = CheckedDesigns(designs, keys.size());
  py::gil_scoped_release release;
  const auto start = std::chrono::steady_clock::now();
  model.EvaluateBatch(keys, checked.data(), static_cast<size_t>(checked.shape(0)), {}, threads);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

py::tuple RunStudy(const runner::RunRequest& request, bool resume, const std::string& directory) {
  std::unique_ptr<runner::StudyOutcome> outcome;
  {
    py::gil_scoped_release release;
    outcome = std::make_unique<runner::StudyOutcome>(
        resume ? runner::ResumeStudyCommand(directory, request.threads, request.quiet)
               : runner::RunStudyCommand(request));
  }
  return py::make_tuple(ToPython(runner::ToJson(outcome->result)),
                        static_cast<int>(outcome->exit_code));
}

py::object ReadCases(const std::string& directory, const std::string& where) {
  const auto reader = runner::CaseReader::Open(directory);
  return ToPython(runner::CasesJson(reader->Cases(where)));
}

void DefineModel(py::module_& m) {
  py::class_<DesignEvaluator, std::shared_ptr<DesignEvaluator>>(m, "_Model")
      .def(py::init([](const std::string& study, const std::vector<std::string>& sets) {
             std::vector<runner::Assignment> overrides;
             for (const auto& text : sets) overrides.push_back(runner::ParseOverride(text));
             return std::make_shared<DesignEvaluator>(study, overrides);
           }),
           py::arg("study"), py::arg("sets") = std::vector<std::string>{})
      .def_property_readonly(
          "name", [](const DesignEvaluator& e) { return std::string(e.base().model->name()); })
      .def_property_readonly(
          "description",
          [](const DesignEvaluator& e) { return std::string(e.base().model->description()); })
      .def("metric_names", [](const DesignEvaluator& e) { return e.base().model->metric_names(); })
      .def("keys_document",
           [](const DesignEvaluator& e) { return ToPython(runner::KeysJson(e.base())); })
      .def("evaluate", &Evaluate, py::arg("design"), py::arg("tables"))
      .def("evaluate_batch", &EvaluateBatch, py::arg("designs"), py::arg("keys"),
           py::arg("threads"), py::arg("metrics"))
      .def("time_batch_in_cpp", &TimeBatchInCpp, py::arg("designs"), py::arg("keys"),
           py::arg("threads"));
}

void DefineStudies(py::module_& m) {
  py::class_<runner::RunRequest>(m, "_RunRequest")
      .def(py::init<>())
      .def_readwrite("study_path", &runner::RunRequest::study_path)
      .def_readwrite("sets", &runner::RunRequest::sets)
      .def_readwrite("out_dir", &runner::RunRequest::out_dir)
      .def_readwrite("threads", &runner::RunRequest::threads)
      .def_readwrite("overwrite", &runner::RunRequest::overwrite)
      .def_readwrite("max_time_s", &runner::RunRequest::max_time_s)
      .def_readwrite("quiet", &runner::RunRequest::quiet)
      .def_readwrite("traces", &runner::RunRequest::traces);
  m.def("_run_study", &RunStudy, py::arg("request"), py::arg("resume"), py::arg("directory"));
  m.def("_read_cases", &ReadCases, py::arg("directory"), py::arg("where"));
  m.def("_models", [] { return ToPython(runner::ModelsJson()); });
}

}  // namespace
}  // namespace railopt::python

PYBIND11_MODULE(_railopt, m) {
  namespace rp = railopt::python;
  m.doc() = "railopt's engine (use the package railopt, not this module)";
  // Bad input, as the CLI's exit 2: a ValueError naming the file, key or line.
  py::register_exception<railopt::UserError>(m, "UserError", PyExc_ValueError);
  m.attr("__version__") = railopt::runner::VersionNumber();
  m.attr("git_revision") = railopt::runner::GitRevision();
  m.attr("format_version") = railopt::runner::kJsonFormatVersion;
  rp::DefineModel(m);
  rp::DefineStudies(m);
  rp::DefineProblem(m);
}
