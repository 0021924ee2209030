// Study kinds over a design space: "optimize" (weighted objective under metric
// constraints, NLopt or Ipopt) and "sweep" (grid or Latin hypercube). The
// study-file shape is documented in docs/optimization.md.
#pragma once

#include <toml++/toml.h>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "optim/design_space.h"
#include "optim/model_problem.h"
#include "runner/recorder.h"
#include "runner/recording_problem.h"
#include "runner/run.h"
#include "runner/study_file.h"

namespace railopt::runner {

// What optimize, sweep (and pareto) studies share: the model study they vary,
// its overrides, and the variables.
struct DesignStudy {
  std::string path;
  ModelStudy model_study;
  std::vector<Assignment> set;  // [study] set = {...}, then --set
  optim::DesignSpace space;
};

// Parses [study] model/set and [[variables]] (keys checked against the model).
DesignStudy LoadDesignStudy(const std::string& path, const std::vector<Assignment>& overrides,
                            const std::set<std::string>& extra_study_keys);

// The recorder and monitor of one design study: created in options.out_dir, or
// reopened there for resume (then every recorded case is loaded for replay).
// Without out_dir nothing is recorded.
struct StudyRecording {
  std::unique_ptr<CaseRecorder> recorder;
  std::unique_ptr<StudyMonitor> monitor;
  // Records the summary and final status; a recorder that failed is reported
  // on stderr and in result->summary["recorder_error"], not thrown.
  void Finish(StudyResult* result);
};
StudyRecording OpenRecording(const std::string& path, const std::string& kind,
                             const RunOptions& options, std::uint64_t seed, long expected_total,
                             double study_wall_time_s);

// [objective] terms = [...] and [[constraints]] of optimize and pareto studies.
std::vector<optim::ObjectiveTerm> ParseObjectiveTerms(const std::string& path,
                                                      const toml::table& objective);
std::vector<optim::MetricConstraint> ParseConstraints(const std::string& path,
                                                      const toml::table& root);

StudyResult RunOptimize(const std::string& path, const RunOptions& options);
StudyResult RunSweep(const std::string& path, const RunOptions& options);

// A case for design point x (values in the keys' units): inputs hold the
// variables, metrics every metric of the model.
CaseResult DesignCase(const std::string& name, const optim::DesignSpace& space,
                      const std::vector<double>& values, const optim::FitnessResult& fitness,
                      const std::string& model_name);

}  // namespace railopt::runner
