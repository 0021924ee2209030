// What one study kind contributes to its report page: its goals, the designs it
// chooses, its sections and its links in the page's navigation. Every part of
// the report that depends on the kind asks its KindReport; the rest of the page
// (statistics, chosen designs, study file) is the same for every kind.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace railopt::runner {
struct ReportOptions;
}

namespace railopt::runner::report {

struct StudyFolder;
struct Selection;
class Page;

class KindReport {
 public:
  virtual ~KindReport() = default;

  // pareto, optimize, sweep: the study varies a model study's parameters; its
  // chosen designs are re-evaluated and shown as "Chosen designs" with their
  // table.
  virtual bool design_study() const { return false; }
  // Legend of the feasible points in a cloud of evaluations.
  virtual std::string feasible_label() const { return "feasible"; }
  // Whether the tables of designs have a column of the weighted objective.
  virtual bool objective_column() const { return false; }

  // Sets folder->goals (the axes of the study's goal).
  virtual void DefineGoals(StudyFolder* folder) const;
  // The metrics that lead the key metrics, before the constraints' metrics and
  // the model's headline metrics. Default: the goals' metrics.
  virtual std::vector<std::string> GoalMetrics(const StudyFolder& folder) const;
  // The front (pareto) and the chosen designs, at most options.max_chosen.
  // Default: every case of the result document.
  virtual Selection Select(const StudyFolder& folder, const ReportOptions& options) const;
  // The kind's sections, between the run statistics and the chosen designs.
  virtual void WriteSections(Page* page, const StudyFolder& folder, const Selection& selection,
                             const ReportOptions& options) const;
  // The links to those sections in the page's navigation.
  virtual void NavLinks(std::ostream& html) const;
};

// The reports of the kinds (each StudyKind's MakeReport returns one of these).
// evaluate: the cases and their metrics; also the report of a kind without a
// section of its own (identify).
std::unique_ptr<KindReport> MakeEvaluateReport();
// reproduce: the cases and the thesis-against-computed table.
std::unique_ptr<KindReport> MakeReproduceReport();
// optimize: the search history, variables, best designs.
std::unique_ptr<KindReport> MakeOptimizeReport();
// sweep: trade-offs between key metrics, variables, best designs.
std::unique_ptr<KindReport> MakeSweepReport();
// pareto: the front, variables, designs on the front; extremes and knee chosen.
std::unique_ptr<KindReport> MakeParetoReport();
// ride-test: the cases' metrics, each run's spectra with their confidence bands
// and its 1/3-octave band rms against the ISO 2631 (1974) boundaries.
std::unique_ptr<KindReport> MakeRideTestReport();
// profile: the cases' metrics, the conicity and contact-angle constant against
// the shift amplitude they are fitted over.
std::unique_ptr<KindReport> MakeProfileReport();
// sensitivity: the inputs, each metric's indices (or elementary effects) as a
// bar chart with their intervals, and the metrics' statistics.
std::unique_ptr<KindReport> MakeSensitivityReport();

}  // namespace railopt::runner::report
