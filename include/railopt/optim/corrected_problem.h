// A multi-objective model problem corrected by a costlier model: the
// multi-fidelity search of `[verify] refine` (docs/optimization.md,
// "Refinement"). For each corrected metric m the decorator reports beside the
// cheap model's m the value m.corrected = m * exp(r_m(u)), r_m a
// CorrectionSurface of the log ratio costly/cheap over the unit box; the
// objectives and constraints on m then use m.corrected. Everything else (the
// evaluation, its failures, the stop request, the batches of a distributed
// study) is the inner problem's.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <railopt/optim/correction_surface.h>
#include <railopt/optim/model_problem.h>
#include <railopt/optim/problem.h>

namespace railopt::optim {

struct MetricCorrection {
  std::string metric;
  CorrectionSurface log_ratio;  // log(costly / cheap) over the unit box
};

// The name of a corrected metric's value: "<metric>.corrected" (the unit stays
// the metric's).
std::string CorrectedMetricName(const std::string& metric);

class CorrectedProblem final : public ForwardingProblem {
 public:
  // `wrapped` must report `objective_metrics` as its objectives and
  // `constraints` as its constraints, in that order (a
  // ModelProblem::MultiObjective over the same goals, possibly decorated).
  CorrectedProblem(std::unique_ptr<Problem> wrapped, std::vector<std::string> objective_metrics,
                   std::vector<MetricConstraint> constraints,
                   std::vector<MetricCorrection> corrections);

  std::string name() const override { return inner().name() + " (corrected)"; }
  FitnessResult Fitness(const std::vector<double>& u) const override;
  std::unique_ptr<Problem> Clone() const override;
  std::vector<FitnessResult> BatchFitness(const std::vector<std::vector<double>>& points,
                                          const std::function<bool()>& stop) const override;

  // Applies the corrections to an evaluation of the inner problem at u.
  void Correct(const std::vector<double>& u, FitnessResult* result) const;

 private:
  std::vector<std::string> objective_metrics_;
  std::vector<MetricConstraint> constraints_;
  std::vector<MetricCorrection> corrections_;
};

}  // namespace railopt::optim
