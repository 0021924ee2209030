// Internal to the runner: the [[data]] entries of an identify study
// (identify_study.cc), each read as one run of the fit: the model with the
// run's assignments, the data file's PSDs of the bins in [fit] band_hz, and
// the data columns mapped to model outputs in the outputs' units.
#pragma once

#include <toml++/toml.h>
#include <string>
#include <vector>

#include <railopt/identify/identify.h>
#include <railopt/model/model.h>
#include <railopt/runner/study/run.h>
#include <railopt/runner/study/study_file.h>
#include <railopt/signal/welch.h>

namespace railopt::runner::identify_detail {

// [fit] band_hz as [low, high].
struct Band {
  const toml::node* node = nullptr;
  double lo = 0.0, hi = 0.0;
};

struct PlannedRun {
  ResolvedModel resolved;  // owns the schema the run's ParameterSet points to
  identify::FitRun run;
};

// What the [[data]] entries share.
struct DataContext {
  const std::string& path;
  const ModelStudy& model_study;
  const Model& model;  // offers spectra
  const std::vector<Assignment>& common;
  const Band& band;
  const RunOptions& options;
  const signal::WelchOptions& welch;  // how a time history's PSDs are computed
};

// The [[data]] entries as runs, in order; UserError naming the entry's key.
std::vector<PlannedRun> ReadRuns(const DataContext& data, const toml::table& root);

}  // namespace railopt::runner::identify_detail
