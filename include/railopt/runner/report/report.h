// `railopt report DIR`: one self-contained HTML page (inline SVG and CSS, no
// script, no network) for a study folder written by `railopt run --out DIR`:
//
// - run statistics (evaluations, failed, infeasible, wall time, evaluations/s,
//   termination, hypervolume) and the study file as it was run;
// - pareto: the front (2-D, or the three pairwise projections of three
//   objectives) over every evaluation, feasible / infeasible / failed apart, the
//   chosen designs (each objective's extreme and the knee) marked;
//   optimize: the objective against the evaluation count and the trade-off of
//   the objective's metrics against the constrained ones;
//   every design study: each design variable against each objective (or, for a
//   sweep, against the model's headline metrics);
// - tables of the best designs (inputs and key metrics with units);
// - for the chosen designs, re-evaluated with their tables: the acceleration
//   PSDs (log-log), 1/3-octave spectra against the ISO 2631 (1974) reduced-comfort
//   boundaries, stroke and actuator force PSDs (vehicle models), time traces
//   (pneumatic models: force desired/actual, stroke, pressures, valve area);
// - reproduce: the thesis-against-computed table.
//
// Sources: DIR/cases.sqlite (every evaluation, the study file and its metadata;
// include/railopt/runner/record/recorder.h) and the result document DIR/<name>.json (the `--json`
// output: the chosen cases and the summary). A folder with only the JSON (kinds
// evaluate, reproduce) gets its spectra and traces from the table CSVs beside it.
// docs/reports.md describes how to read the page.
//
// The code, in runner/report/: study_folder (reading the folder) and
// study_outline.cc (reading the recorded study text), selection (the front,
// knee and chosen designs), reevaluation (spectra and traces of the chosen
// designs), page and style.cc (the HTML document), kind_report.h (what each
// study kind contributes) with one <kind>_section.cc per kind, figures,
// design_table and chosen_section (shared sections), svg_* (the plots).
#pragma once

#include <string>
#include <vector>

namespace railopt::runner {

struct ReportOptions {
  // Re-evaluate the chosen designs with record_tables to plot their spectra and
  // traces (a few model evaluations). false: use table CSVs in the folder only.
  bool evaluate_designs = true;
  // Rows of each best-designs table (>= 1).
  int table_rows = 12;
  // Metrics to plot against the design variables and to list in the tables
  // (empty: the study's objectives and constraints, else the model's headline
  // metrics such as rms_front_accel_g, avg_power_kw, rms_rear_stroke_in).
  std::vector<std::string> metrics;
  // The study file, for a folder without a case database (evaluate, reproduce)
  // whose JSON does not name it. Empty: shown as unknown.
  std::string study_path;
  // Most chosen designs re-evaluated and plotted (>= 1).
  int max_chosen = 5;
  // Above this many recorded evaluations the clouds draw a deterministic
  // sample of this many, with every design the page shows individually (the
  // front, the best by each key metric, the search's improvements) kept
  // exactly; the page says so. Bounds the page's size at any case count
  // (docs/reports.md). >= 1.
  int cloud_cases = 10000;

  bool IsValid(std::string* error) const;
};

// The page as a string (for tests). Throws UserError naming the folder when it
// holds no study (neither cases.sqlite nor a result JSON), or when a file in it
// is not what it claims to be (a corrupt database).
std::string ReportHtml(const std::string& directory, const ReportOptions& options);

// Writes DIR/report.html (to a temporary name, then renamed).
void WriteReport(const std::string& directory, const ReportOptions& options);

}  // namespace railopt::runner
