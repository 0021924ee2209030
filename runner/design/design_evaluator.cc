#include <railopt/runner/design/design_evaluator.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <railopt/core/error.h>
#include <railopt/model/model_registry.h>
#include <railopt/model/thread_instances.h>
#include <railopt/optim/batch_evaluator.h>
#include <railopt/runner/study/study_search.h>

namespace railopt::runner {
namespace {

bool IsStudyFile(const std::string& text) {
  return text.size() > 5 && text.compare(text.size() - 5, 5, ".toml") == 0;
}

ModelStudy OpenStudy(const std::string& study_or_model) {
  // A study file, or a study of that name (./studies, the installed share);
  // else a registered model with its defaults.
  if (IsStudyFile(study_or_model) || !FindStudyFile(study_or_model).empty())
    return LoadModelStudy(study_or_model, "a model (railopt.Model, DesignEvaluator)");
  ModelStudy study;
  study.path = study_or_model;
  study.model_name = study_or_model;
  study.name = study_or_model;
  return study;
}

// Design `row` of a batch on `model`: the base parameters with the row's
// values applied as --set would apply them.
Evaluation EvaluateRow(const Model& model, const ParameterSet& base,
                       const std::vector<const ParameterSpec*>& specs, const double* row,
                       size_t index) {
  ParameterSet parameters = base;
  try {
    const SourceLocation where{"<batch row " + std::to_string(index) + ">", 0};
    for (size_t k = 0; k < specs.size(); ++k) {
      ParameterValue value = row[k];
      if (specs[k]->kind == ParameterSpec::Kind::kInteger && std::isfinite(row[k]) &&
          row[k] == std::floor(row[k])) {
        value = static_cast<std::int64_t>(row[k]);
      }
      Apply(Assignment{specs[k]->key, value, where}, &parameters);
    }
    model.Validate(parameters);
  } catch (const UserError& error) {
    return Evaluation::Failure(EvaluationStatus::kInfeasibleDesign, error.what());
  }
  try {
    Evaluation evaluation = model.Evaluate(parameters, EvaluationOptions{});
    std::string bad;
    if (evaluation.ok() && !evaluation.metrics.AllFinite(&bad)) {
      return Evaluation::Failure(EvaluationStatus::kNonFinite, "metric " + bad + " is not finite");
    }
    return evaluation;
  } catch (const std::exception& error) {
    return Evaluation::Failure(EvaluationStatus::kInfeasibleDesign,
                               std::string("evaluation error: ") + error.what());
  }
}

void StoreRow(const Evaluation& evaluation, size_t row, BatchResult* result) {
  const size_t columns = result->metric_names.size();
  result->status[row] = evaluation.status;
  if (!evaluation.ok()) {
    result->reasons[row] = evaluation.reason;
    return;
  }
  for (size_t column = 0; column < columns; ++column) {
    const double* value = evaluation.metrics.Find(result->metric_names[column]);
    if (value != nullptr) result->values[row * columns + column] = *value;
  }
}

}  // namespace

DesignEvaluator::DesignEvaluator(const std::string& study_or_model,
                                 const std::vector<Assignment>& overrides)
    : study_(OpenStudy(study_or_model)), base_(Resolve(study_, overrides)) {}

CaseResult DesignEvaluator::Evaluate(const std::vector<Assignment>& design,
                                     bool record_tables) const {
  // The parameters of `railopt run STUDY --set ...`: the study's values, the
  // overrides, then the design's, applied in that order; the first two were
  // applied once, at construction.
  ParameterSet parameters = base_.parameters;
  for (const auto& assignment : design) Apply(assignment, &parameters);
  base_.model->Validate(parameters);
  RunOptions options;
  options.record_tables = record_tables;
  if (base_.model->thread_safety() == ThreadSafety::kConstant) {
    return EvaluateCase(study_.name, *base_.model, parameters, options);
  }
  // Concurrent callers (Python threads) each need their own instance.
  const std::unique_ptr<Model> instance = base_.model->Clone();
  return EvaluateCase(study_.name, *instance, parameters, options);
}

void DesignEvaluator::CheckBatchKeys(const std::vector<std::string>& keys) const {
  for (const auto& key : keys) {
    const ParameterSpec* spec = base_.model->schema().Find(key);
    if (spec == nullptr) throw UserError(SourceLocation{}, key, "unknown key (see `railopt keys`)");
    if (spec->kind != ParameterSpec::Kind::kReal && spec->kind != ParameterSpec::Kind::kInteger) {
      throw UserError(SourceLocation{}, key,
                      "a batch sets numbers only; this key takes a choice, a flag or a path");
    }
  }
}

std::vector<std::string> DesignEvaluator::BatchMetrics(
    const std::vector<std::string>& metrics) const {
  const std::vector<std::string> known = base_.model->metric_names();
  if (metrics.empty()) return known;
  for (const auto& metric : metrics) {
    if (std::find(known.begin(), known.end(), metric) == known.end()) {
      throw UserError(SourceLocation{}, metric,
                      "the model " + std::string(base_.model->name()) + " reports no such metric");
    }
  }
  return metrics;
}

BatchResult DesignEvaluator::EvaluateBatch(const std::vector<std::string>& keys,
                                           const double* values, size_t rows,
                                           const std::vector<std::string>& metrics,
                                           int threads) const {
  CheckBatchKeys(keys);
  BatchResult result;
  result.metric_names = BatchMetrics(metrics);
  result.values.assign(rows * result.metric_names.size(), std::numeric_limits<double>::quiet_NaN());
  result.status.assign(rows, EvaluationStatus::kOk);
  result.reasons.assign(rows, "");
  std::vector<const ParameterSpec*> specs;
  for (const auto& key : keys) specs.push_back(base_.model->schema().Find(key));
  const ThreadInstances<Model> instances(*base_.model, optim::ResolveThreads(threads));
  const auto count = static_cast<std::int64_t>(rows);
#pragma omp parallel for schedule(dynamic) num_threads(instances.threads())
  for (std::int64_t row = 0; row < count; ++row) {
    const auto index = static_cast<size_t>(row);
    const Model& model = instances.ForThread(omp_get_thread_num());
    StoreRow(EvaluateRow(model, base_.parameters, specs, values + index * keys.size(), index),
             index, &result);
  }
  return result;
}

}  // namespace railopt::runner
