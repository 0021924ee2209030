// A model study opened for callers that evaluate designs themselves: the
// Python package (python/), library users, scripts driving their own
// optimizer. One design at a time, exactly as `railopt run STUDY --set ...`
// evaluates it, or a batch of numeric designs across OpenMP threads.
//
// Thread safety: a DesignEvaluator is immutable once opened; Evaluate() and
// EvaluateBatch() may be called concurrently (each batch clones the model per
// thread when the model asks for it, ThreadSafety::kBasic).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <railopt/model/model.h>
#include <railopt/runner/study/run.h>
#include <railopt/runner/study/study_file.h>

namespace railopt::runner {

// Metrics of a batch, row-major: value(row, column) is metric `column` of design
// `row`, NaN where the design failed (status says why).
struct BatchResult {
  std::vector<std::string> metric_names;
  std::vector<double> values;  // rows x metric_names.size()
  std::vector<EvaluationStatus> status;
  std::vector<std::string> reasons;  // empty for a design that evaluated
  size_t rows() const { return status.size(); }
  double value(size_t row, size_t column) const {
    return values[row * metric_names.size() + column];
  }
};

class DesignEvaluator {
 public:
  // `study_or_model`: a model study file (a path ending in .toml) or the name
  // of a registered model (its defaults). `overrides` apply on top, as --set
  // does. Throws UserError naming the file or key.
  explicit DesignEvaluator(const std::string& study_or_model,
                           const std::vector<Assignment>& overrides = {});

  const ModelStudy& study() const { return study_; }
  const ResolvedModel& base() const { return base_; }

  // One design: values as --set takes them (a number in the key's unit, a
  // string for a choice, "NUMBER UNIT"). Throws UserError for a bad key or
  // value; a design that fails to evaluate is a status in the result.
  CaseResult Evaluate(const std::vector<Assignment>& design, bool record_tables = false) const;

  // `rows` designs, row-major in `values` (rows x keys.size()), each value in
  // its key's unit. `keys` must name real or integer parameters, `metrics`
  // (empty: all the model's metrics, in its order) metrics it reports: else
  // UserError before anything is evaluated. A value out of its key's range, or
  // a design the model rejects, is a failed row (kInfeasibleDesign).
  // threads <= 0: all cores. Rows are independent: the result does not depend
  // on the number of threads.
  BatchResult EvaluateBatch(const std::vector<std::string>& keys, const double* values, size_t rows,
                            const std::vector<std::string>& metrics, int threads) const;

 private:
  void CheckBatchKeys(const std::vector<std::string>& keys) const;
  std::vector<std::string> BatchMetrics(const std::vector<std::string>& metrics) const;

  ModelStudy study_;
  ResolvedModel base_;  // the study with the overrides, resolved once
};

}  // namespace railopt::runner
