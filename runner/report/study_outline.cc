// The outline of the recorded study that the report needs, read by the study
// kind's own parser: the report and the run cannot disagree on what a study
// file says.
#include <string>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/runner/design/design_study.h>
#include <railopt/runner/report/study_folder.h>

namespace railopt::runner::report {
namespace {

void ReadDesign(const DesignStudy& design, StudyFolder* f) {
  for (const auto& v : design.space.variables()) {
    f->variables.push_back({v.key, "", v.scale == optim::Variable::Scale::kLog});
  }
  for (const auto& c : design.constraints) {
    f->constraints.push_back({c.metric, c.sense == optim::MetricConstraint::Sense::kMax, c.bound});
  }
  f->constraint_tolerance = design.constraint_tolerance;
  f->objective_metrics = design.objectives;
  for (const auto& term : design.terms) f->objective_terms.push_back(term.metric);
  f->model_path = design.model_study.path;
  f->base_assignments = design.set;
  if (!design.scenarios.empty()) {
    const optim::Scenario& first = design.scenarios.front();
    f->spectra_scenario = first.name;
    for (const auto& [key, value] : first.set)
      f->base_assignments.push_back({key, value, first.where});
  }
}

}  // namespace

void ReadStudyFile(StudyFolder* f, const std::vector<Assignment>& overrides) {
  if (f->study_text.empty() || f->study_kind == nullptr) return;
  RunOptions options;
  options.overrides = overrides;
  options.show_progress = false;
  std::unique_ptr<StudySpec> spec;
  try {
    spec = ParseStudy(StudySource{f->study_path, f->study_text}, options);
  } catch (const UserError& error) {
    f->warnings.push_back("the study file does not parse: " + std::string(error.what()));
    return;
  }
  if (f->title.empty()) f->title = spec->description;
  if (const DesignStudy* design = spec->design()) ReadDesign(*design, f);
}

}  // namespace railopt::runner::report
