// A study's progress over its evaluations, kept up as its cases come in (in
// id order, a few numbers each: CaseOutcome): the counts of ok, infeasible and
// failed evaluations; for a single-objective study the best feasible objective
// so far, for a multi-objective one its front (the ids of the non-dominated
// feasible evaluations) and the front's hypervolume against the study's
// reference point (optim::Hypervolume), or without one the front's size.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <railopt/runner/record/recorder.h>

namespace railopt::runner::serve {

class ProgressHistory {
 public:
  // `reference`: the study's hypervolume reference point (empty: none);
  // `tolerance`: the constraint tolerance (feasible: every g <= tolerance).
  ProgressHistory(std::vector<double> reference, double tolerance)
      : reference_(std::move(reference)), tolerance_(tolerance) {}

  void Add(const CaseOutcome& outcome);

  struct Point {
    double evaluations = 0.0;
    double value = 0.0;
  };
  // The progress value at checkpoints (spaced by about 2 % of the evaluations
  // so far, so a million cases keep a few hundred points) and at the last case.
  std::vector<Point> Points() const;
  // "best feasible objective", "front hypervolume", "designs on the front";
  // empty while no evaluation had an objective.
  std::string ValueLabel() const;
  double Current() const;

  std::vector<std::int64_t> FrontIds() const;
  std::int64_t evaluations() const { return evaluations_; }
  std::int64_t failed() const { return failed_; }
  std::int64_t infeasible() const { return infeasible_; }

 private:
  double Value() const;
  bool HasHypervolume() const;
  void AddToFront(const std::vector<double>& objectives, std::int64_t id);

  std::vector<double> reference_;
  double tolerance_;
  std::int64_t evaluations_ = 0, failed_ = 0, infeasible_ = 0;
  bool multi_ = false, single_ = false;
  double best_ = 0.0;
  std::vector<std::pair<std::vector<double>, std::int64_t>> front_;
  // The front's value, computed again only after the front changed.
  mutable bool front_changed_ = false;
  mutable double front_value_ = 0.0;
  std::int64_t next_checkpoint_ = 1;
  std::vector<Point> points_;
};

}  // namespace railopt::runner::serve
