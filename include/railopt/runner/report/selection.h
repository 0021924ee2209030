// Which designs the report shows in detail: the Pareto front, its knee and
// extremes, the optimum, a sweep's minima, the cases of an evaluate study.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <railopt/model/model.h>
#include <railopt/runner/report/study_folder.h>

namespace railopt::runner::report {

struct Chosen {
  Design design;
  std::string role;       // "best", "knee", "min rms front accel"
  Evaluation evaluation;  // re-evaluated, with tables (or tables read from CSV)
  bool has_tables = false;
};

struct Selection {
  std::vector<Design> front;  // pareto: the front, ordered by the first goal; else empty
  std::vector<Chosen> chosen;
};

// The front: the result document's front cases when present (the study's own
// answer), else the non-dominated feasible recorded evaluations on the goals.
// Ordered by the first goal. Needs at least two goals.
std::vector<Design> FrontDesigns(const StudyFolder& f);

// The knee of a front on the goals (optim::KneeIndex, include/railopt/optim/pareto.h).
size_t KneeIndex(const std::vector<Design>& front, const std::vector<Goal>& goals);

// The chosen designs of each kind, at most max_chosen; a design chosen twice
// (same inputs) is listed once with both roles.
// Each goal's minimum on the front, its knee (three designs or more) and the
// result document's weighted optimum.
std::vector<Chosen> ChooseOnFront(const StudyFolder& f, const std::vector<Design>& front,
                                  int max_chosen);
// The optimizer's answer, else the best feasible recorded evaluation.
std::vector<Chosen> ChooseOptimum(const StudyFolder& f, int max_chosen);
// The lowest value of the first key metric and of the first key metric in
// another unit.
std::vector<Chosen> ChooseSweepMinima(const StudyFolder& f, int max_chosen);
// Every case of the result document, by its name.
std::vector<Chosen> ChooseResultCases(const StudyFolder& f, int max_chosen);

}  // namespace railopt::runner::report
