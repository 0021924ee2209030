#include <railopt/model/model.h>

#include <cmath>
#include <limits>

namespace railopt {

namespace {

constexpr EnumName<EvaluationStatus> kEvaluationStatusNames[] = {
    {EvaluationStatus::kOk, "ok"},
    {EvaluationStatus::kUnstable, "unstable"},
    {EvaluationStatus::kIntegratorFailure, "integrator-failure"},
    {EvaluationStatus::kNonFinite, "non-finite"},
    {EvaluationStatus::kInfeasibleDesign, "infeasible-design"},
    {EvaluationStatus::kNotConverged, "not-converged"},
    {EvaluationStatus::kTimeout, "timeout"},
    {EvaluationStatus::kNotEvaluated, "not-evaluated"}};

}  // namespace

const char* ToString(EvaluationStatus status) { return EnumToName(kEvaluationStatusNames, status); }

std::optional<EvaluationStatus> ParseEvaluationStatus(std::string_view name) {
  return EnumFromName(kEvaluationStatusNames, name);
}

Metrics::Metrics(std::shared_ptr<const NameList> expected) : expected_(std::move(expected)) {
  RAILOPT_CHECK(expected_ != nullptr, "Metrics: null name list");
  values_.reserve(expected_->size());
}

std::shared_ptr<const Metrics::NameList> Metrics::MakeNameList(NameList names) {
  for (size_t i = 0; i < names.size(); ++i) {
    for (size_t j = 0; j < i; ++j)
      RAILOPT_CHECK(names[i] != names[j], "metric name listed twice: " + names[i]);
  }
  return std::make_shared<const NameList>(std::move(names));
}

const std::string& Metrics::name(size_t i) const {
  return own_names_.empty() ? (*expected_)[i] : own_names_[i];
}

void Metrics::Add(std::string_view name, double value) {
  const size_t i = values_.size();
  // The expected list has no repeats, so following it needs no duplicate check.
  if (!std::isfinite(value) && first_not_finite_ == kNone) first_not_finite_ = i;
  if (own_names_.empty() && expected_ != nullptr && i < expected_->size() &&
      (*expected_)[i] == name) {
    values_.push_back(value);
    return;
  }
  RAILOPT_CHECK(Find(name) == nullptr, "metric reported twice: " + std::string(name));
  if (own_names_.empty() && i > 0) own_names_.assign(expected_->begin(), expected_->begin() + i);
  own_names_.emplace_back(name);
  values_.push_back(value);
}

void Metrics::AddAbsent(std::string_view name) {
  // Add() would take the NaN for a computed value that is not finite.
  const size_t first_not_finite = first_not_finite_;
  Add(name, std::numeric_limits<double>::quiet_NaN());
  first_not_finite_ = first_not_finite;
}

void Metrics::AddRecorded(std::string_view name, double value) {
  if (IsAbsent(value)) {
    AddAbsent(name);
  } else {
    Add(name, value);
  }
}

const double* Metrics::Find(std::string_view name) const {
  for (size_t i = 0; i < values_.size(); ++i) {
    if (this->name(i) == name) return &values_[i];
  }
  return nullptr;
}

double Metrics::Get(std::string_view name) const {
  const double* value = Find(name);
  RAILOPT_CHECK(value != nullptr, "no metric named " + std::string(name));
  return *value;
}

bool Metrics::AllFinite(std::string* first_bad) const {
  if (first_not_finite_ == kNone) return true;
  if (first_bad) *first_bad = name(first_not_finite_);
  return false;
}

Evaluation Evaluation::Failure(EvaluationStatus status, std::string reason) {
  Evaluation evaluation;
  evaluation.status = status;
  evaluation.reason = std::move(reason);
  return evaluation;
}

void Model::Validate(const ParameterSet& /*parameters*/) const {}

bool Model::ComputesMetric(const ParameterSet&, std::string_view, MetricRequirement*) const {
  return true;
}

void RequireComputedMetric(const Model& model, const ParameterSet& parameters,
                           const std::string& metric, std::string_view role,
                           const SourceLocation& where, const std::string& key,
                           std::string_view context) {
  MetricRequirement needed;
  if (model.ComputesMetric(parameters, metric, &needed)) return;
  std::string message = std::string(role) + " `" + metric + "`";
  if (!context.empty()) message += " (" + std::string(context) + ")";
  throw UserError(where, key,
                  message + " is not computed by this configuration: set " + needed.setting);
}

bool Model::MetricGradients(const ParameterSet&, const std::vector<std::string>&,
                            const std::vector<std::string>&,
                            std::vector<std::vector<double>>*) const {
  return false;
}

bool Model::HasMetricGradients(const std::vector<std::string>&) const { return false; }

}  // namespace railopt
