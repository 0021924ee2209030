// Reading a study's evaluations for the report without holding them all: the
// database's cases are read in chunks of ids, each tallied for the run
// statistics and the key metrics, and kept only when the page draws it.
//
// Up to ReportOptions::cloud_cases cases every case is kept (the page is the
// one every small study always had). Above it the clouds draw a fixed-size
// deterministic sample: the cloud_cases cases whose id hashes lowest
// (splitmix64, a bijection: exactly that many, the same at every report of the
// database, with no stride to alias with a grid or a population), plus every
// design a section shows or chooses from all evaluations, kept exactly: the
// non-dominated feasible designs on the goals, the table_rows lowest ok
// designs by each candidate key metric, and each feasible evaluation that
// lowered the best objective so far. Over that subset the sections' own
// searches (the front, the minima, the best-so-far staircase) find what they
// would over every case.
#pragma once

#include <string>
#include <vector>

#include <railopt/runner/record/recorder.h>
#include <railopt/runner/report/study_folder.h>

namespace railopt::runner::report {

// The design of a recorded case (its vectors moved out of `c`); feasible when
// ok and within `tolerance` on every constraint.
Design FromRecord(RecordedCase&& c, double tolerance);

// The model's headline metrics, the key metrics after the goals' and the
// constraints' (the first of them a design computes).
const std::vector<std::string>& HeadlineMetrics();

// Matches the result document's cases to their recorded twins (same inputs,
// SameInputs), each to the first twin in evaluation order: the twin's id,
// feasibility and goals, which the document does not carry. The cases are
// sorted by their inputs, so each recorded case costs a binary search, not a
// pass over the document (a sweep's document lists every case).
class TwinMatcher {
 public:
  explicit TwinMatcher(std::vector<Design>* result_cases);
  void Match(const Design& recorded);

 private:
  struct Row {
    std::vector<double> values;  // in the order of keys_
    size_t index = 0;            // into *cases_
    bool matched = false;
  };
  std::vector<Design>* cases_;
  std::vector<std::string> keys_;  // the first case's input names
  std::vector<Row> rows_;          // the cases with those inputs, sorted by values
  std::vector<size_t> others_;     // cases with other inputs, searched in turn
};

// f->all, f->tally and f->cloud from the database, as the file's comment
// says. Needs f->goals, f->constraints and the kind's report set; matches
// f->result_cases to their twins.
void StreamEvaluations(StudyFolder* f, const CaseReader& reader, const ReportOptions& options);

}  // namespace railopt::runner::report
