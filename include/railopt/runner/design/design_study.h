// What the design-study kinds (optimize, sweep, pareto; runner/kinds/) share:
// the model study they vary, its variables, goals and constraints, and the
// recording of every case. The study-file shape is in docs/optimization.md.
#pragma once

#include <toml++/toml.h>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <railopt/optim/design_space.h>
#include <railopt/optim/model_problem.h>
#include <railopt/optim/scenarios.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/record/recording_problem.h>
#include <railopt/runner/study/run.h>
#include <railopt/runner/study/study_file.h>
#include <railopt/runner/study/study_kind.h>

namespace railopt::runner {

// The design a design study varies, as its study file gives it.
struct DesignStudy {
  std::string path;
  ModelStudy model_study;
  std::vector<Assignment> set;  // [study] set = {...}, then --set
  optim::DesignSpace space;
  std::vector<size_t> levels;                        // [[variables]] levels (grid sweeps)
  double max_wall_time_s = 0.0;                      // [study] max_wall_time_s (0: none)
  double evaluation_timeout_s = 0.0;                 // [study] evaluation_timeout_s (0: none)
  std::vector<std::string> objectives;               // pareto: [objectives] metrics
  std::vector<optim::ObjectiveTerm> terms;           // [objective] terms (weighted sum)
  std::vector<optim::MetricConstraint> constraints;  // [[constraints]]
  double constraint_tolerance = 1.0e-6;              // [optimizer] constraint_tolerance
  std::vector<optim::Scenario>
      scenarios;  // [[scenarios]] (include/railopt/runner/design/study_scenarios.h)
};

// Parses [study] model/set/max_wall_time_s/evaluation_timeout_s, [[variables]] (keys checked
// against the model) and [[scenarios]]. The kind parses its goals and constraints.
DesignStudy LoadDesignStudy(const StudySource& source, const toml::table& root,
                            const std::vector<Assignment>& overrides);
// Its [study] part only (model, set and --set, the time limits): the design
// space is the caller's.
DesignStudy LoadStudyModel(const StudySource& source, const toml::table& root,
                           const std::vector<Assignment>& overrides);

// The spec of a design-study kind.
struct DesignStudySpec : StudySpec {
  DesignStudy study;
  const DesignStudy* design() const override { return &study; }
};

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
StudyRecording OpenRecording(const StudySpec& spec, const RunOptions& options, std::uint64_t seed,
                             long expected_total);

// How the runner stopped a study (kInterrupted on a signal, kBudgetSpent when
// its wall-time budget passed); none when it did not.
std::optional<StudyStatus> RunnerStop(const StudyMonitor& monitor);
// The termination a design study reports: the runner's stop reason
// (StopTermination: "interrupted", "wall-time-budget") where it stopped the
// driver, else the driver's own.
std::string StopReason(const StudyMonitor& monitor, const std::string& driver_termination);

// [objective] terms = [...] and [[constraints]] of optimize and pareto studies.
std::vector<optim::ObjectiveTerm> ParseObjectiveTerms(const std::string& path,
                                                      const toml::table& objective);
std::vector<optim::MetricConstraint> ParseConstraints(const std::string& path,
                                                      const toml::table& root);

// A case for design point x (values in the keys' units): inputs hold the
// variables, metrics every metric of the model.
CaseResult DesignCase(const std::string& name, const optim::DesignSpace& space,
                      const std::vector<double>& values, const optim::FitnessResult& fitness,
                      const std::string& model_name);

}  // namespace railopt::runner
