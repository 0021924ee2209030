#include <railopt/runner/design/verify_study.h>

#include <algorithm>
#include <cstdio>
#include <map>

#include <railopt/optim/batch_evaluator.h>
#include <railopt/optim/model_problem.h>
#include <railopt/runner/record/recording_problem.h>

namespace railopt::runner {
namespace {

// One of the three runs a verified design may have, by its recorded outcome.
enum class Run { kVerify, kPairedVerify, kPairedSearch };

const Evaluation& RecordedRun(const VerifiedDesign& d, Run run) {
  return run == Run::kVerify         ? d.verify
         : run == Run::kPairedVerify ? d.paired_verify
                                     : d.paired_search;
}

// A resumed study's runs of `run`, by their exact point, for replay.
std::map<std::string, RecordedCase> ReplayOf(const Verification& recorded, Run run) {
  std::map<std::string, RecordedCase> replay;
  for (const auto& d : recorded.verified) {
    if (!d.evaluated || (run != Run::kVerify && !d.paired)) continue;
    const Evaluation& e = RecordedRun(d, run);
    RecordedCase c;
    c.point = d.point;
    c.inputs = d.inputs;
    c.status = e.status;
    c.reason = e.reason;
    c.metrics = e.metrics;
    replay.emplace(PointKey(d.point), std::move(c));
  }
  return replay;
}

// Adds `role` to the design at `point` if one is listed, else lists it.
void AddDesign(const std::string& role, const optim::ParetoFront& front, size_t index,
               std::vector<DesignToVerify>* designs) {
  for (auto& d : *designs) {
    if (d.point == front.points[index]) {
      d.role += ", " + role;
      return;
    }
  }
  designs->push_back({role, front.points[index], front.results[index]});
}

std::string SkippedNote(const Verification& v) {
  std::string list;
  for (const auto& key : v.skipped_keys) list += (list.empty() ? "" : ", ") + key;
  return "verify model " + v.model_file + " has no key " + list +
         " of [study] set / --set: not applied to it";
}

struct BatchCount {
  long evaluated = 0, replayed = 0;
  bool stopped = false;
};

// Evaluates `points` on `study` with `set` under the study's stop request and
// what is left of its wall-time budget; `replay` answers recorded points.
std::vector<optim::FitnessResult> EvaluateBatch(
    const ModelStudy& study, const std::vector<Assignment>& set, const DesignStudy& design,
    const std::vector<std::vector<double>>& points, std::map<std::string, RecordedCase> replay,
    const RunOptions& options, StudyRecording* recording, BatchCount* count) {
  if (points.empty()) return {};
  ResolvedModel resolved = Resolve(study, set);
  const auto problem = optim::ModelProblem::MetricsOnly(std::move(resolved.model),
                                                        resolved.parameters, design.space);
  StudyMonitor monitor;
  monitor.replay = std::move(replay);
  monitor.expected_total = static_cast<long>(points.size());
  monitor.show_progress = options.show_progress;
  monitor.start = recording->monitor->start;
  monitor.max_wall_time_s = recording->monitor->max_wall_time_s;
  RecordingProblem recorded(problem->Clone(), &design.space, &monitor);
  auto results = optim::BatchEvaluator(recorded, options.threads).Evaluate(points);
  count->evaluated += monitor.evaluated.load();
  count->replayed += monitor.replayed.load();
  count->stopped = count->stopped || optim::BatchEvaluator::AnySkipped(results);
  if (monitor.budget_spent) recording->monitor->budget_spent = true;
  return results;
}

// The verified designs from the verify batch's results (before the paired runs).
std::vector<VerifiedDesign> DesignsOf(const DesignStudy& design,
                                      const std::vector<DesignToVerify>& designs,
                                      const std::vector<optim::FitnessResult>& results, int round) {
  std::vector<VerifiedDesign> verified;
  for (size_t i = 0; i < designs.size(); ++i) {
    VerifiedDesign d;
    d.role =
        round == 0 ? designs[i].role : "round-" + std::to_string(round) + " " + designs[i].role;
    d.round = round;
    d.point = designs[i].point;
    const std::vector<double> values = design.space.FromUnit(d.point);
    for (size_t k = 0; k < values.size(); ++k)
      d.inputs.emplace_back(design.space.variables()[k].key, values[k]);
    d.search = designs[i].search.metrics;
    d.evaluated = results[i].evaluated();
    d.verify = results[i].ToEvaluation();
    verified.push_back(std::move(d));
  }
  return verified;
}

// With paired seeds: the reference runs of the designs whose verify run
// succeeded, on the verify model (same seeds) and on the search model.
void EvaluatePaired(const VerifySpec& spec, const DesignStudy& design, const Verification& recorded,
                    const RunOptions& options, StudyRecording* recording, VerifyRound* round) {
  std::vector<size_t> index;
  std::vector<std::vector<double>> points;
  for (size_t i = 0; i < round->designs.size(); ++i) {
    if (!round->designs[i].verify.ok()) continue;
    index.push_back(i);
    points.push_back(round->designs[i].point);
  }
  std::vector<Assignment> verify_set = spec.set, search_set = design.set;
  verify_set.insert(verify_set.end(), spec.paired_set.begin(), spec.paired_set.end());
  search_set.insert(search_set.end(), spec.paired_set.begin(), spec.paired_set.end());
  BatchCount verify_count, search_count;
  const auto time =
      EvaluateBatch(spec.model_study, verify_set, design, points,
                    ReplayOf(recorded, Run::kPairedVerify), options, recording, &verify_count);
  const auto search =
      EvaluateBatch(design.model_study, search_set, design, points,
                    ReplayOf(recorded, Run::kPairedSearch), options, recording, &search_count);
  for (size_t k = 0; k < index.size(); ++k) {
    VerifiedDesign& d = round->designs[index[k]];
    d.paired = true;
    d.paired_verify = time[k].ToEvaluation();
    d.paired_search = search[k].ToEvaluation();
    if (!time[k].evaluated() || !search[k].evaluated()) d.evaluated = false;
  }
  round->evaluated += verify_count.evaluated;
  round->replayed += verify_count.replayed;
  round->paired_search_evaluated += search_count.evaluated;
  round->stopped = round->stopped || verify_count.stopped || search_count.stopped;
}

}  // namespace

std::vector<DesignToVerify> FrontDesignsToVerify(const optim::ParetoFront& front,
                                                 const std::vector<std::string>& objectives,
                                                 const VerifySpec& spec) {
  std::vector<DesignToVerify> chosen;
  if (!front.feasible || front.empty()) return chosen;
  switch (spec.designs) {
    case VerifySpec::Designs::kBest:
      for (size_t k = 0; k < objectives.size(); ++k) {
        size_t best = 0;
        for (size_t i = 1; i < front.size(); ++i) {
          if (front.objectives[i][k] < front.objectives[best][k]) best = i;
        }
        AddDesign("best " + objectives[k], front, best, &chosen);
      }
      break;
    case VerifySpec::Designs::kKnee:
      AddDesign("knee", front, optim::KneeIndex(front.objectives), &chosen);
      break;
    case VerifySpec::Designs::kFront:
    case VerifySpec::Designs::kEveryNth:
      for (size_t i = 0; i < front.size(); i += spec.every) {
        char name[32];
        std::snprintf(name, sizeof name, "front-%03zu", i);
        AddDesign(name, front, i, &chosen);
      }
      break;
  }
  return chosen;
}

VerifyRound EvaluateDesigns(const VerifySpec& spec, const DesignStudy& design,
                            const std::vector<DesignToVerify>& designs, int round,
                            const Verification& recorded, const RunOptions& options,
                            StudyRecording* recording) {
  VerifyRound out;
  if (options.show_progress) {
    std::fprintf(stderr, "[railopt] verifying %zu designs on %s (model %s)%s\n", designs.size(),
                 spec.model_file.c_str(), spec.model_study.model_name.c_str(),
                 spec.rules.paired_seeds ? ", each with its paired reference" : "");
  }
  std::vector<std::vector<double>> points;
  for (const auto& d : designs) points.push_back(d.point);
  BatchCount count;
  const auto results = EvaluateBatch(spec.model_study, spec.set, design, points,
                                     ReplayOf(recorded, Run::kVerify), options, recording, &count);
  out.designs = DesignsOf(design, designs, results, round);
  out.evaluated = count.evaluated;
  out.replayed = count.replayed;
  out.stopped = count.stopped;
  for (const auto& d : out.designs) {
    if (d.evaluated && !d.verify.ok()) ++out.failed;
  }
  if (spec.rules.paired_seeds) EvaluatePaired(spec, design, recorded, options, recording, &out);
  for (auto& d : out.designs) Judge(spec.rules, &d);
  return out;
}

Verification EmptyVerification(const VerifySpec& spec, const DesignStudy& design) {
  Verification v;
  v.model_file = spec.model_file;
  v.designs = spec.designs_text;
  v.search_model = design.model_study.model_name;
  v.verify_model = spec.model_study.model_name;
  v.skipped_keys = spec.skipped_keys;
  v.paired_seeds = spec.rules.paired_seeds;
  v.duration_min = spec.duration_min;
  v.realizations = spec.rules.realizations;
  v.ride_tolerance = spec.rules.ride_tolerance;
  v.ride_metrics = spec.rules.ride_metrics;
  v.max_contact_rate_per_min = spec.rules.max_contact_rate_per_min;
  v.contact_limit_from = spec.rules.contact_limit_from;
  v.objectives = spec.objectives;
  v.reference_point = spec.reference_point;
  v.verified_hypervolume = spec.reference_point.empty() ? std::nan("") : 0.0;
  v.refined = spec.refine;
  v.refinement.max_rounds = spec.refine_rounds;
  return v;
}

Verification RecordedVerification(const StudyRecording& recording) {
  if (!recording.recorder) return {};
  const auto text = recording.recorder->State("verification");
  if (!text) return {};
  return VerificationFromJson(nlohmann::json::parse(*text, nullptr, false));
}

void StoreVerification(const Verification& v, StudyRecording* recording, StudyResult* result) {
  try {
    if (recording->recorder) recording->recorder->SetState("verification", ToJson(v).dump());
  } catch (const UserError& error) {
    std::fprintf(stderr, "[railopt] error: %s\n", error.what());
    result->recorder_error = error.what();
  }
}

void VerifyDesigns(const VerifySpec& spec, const DesignStudy& design,
                   const std::vector<DesignToVerify>& designs, const std::string& empty_note,
                   const RunOptions& options, StudyRecording* recording, StudyResult* result) {
  Verification v = EmptyVerification(spec, design);
  if (!v.skipped_keys.empty() && options.show_progress)
    std::fprintf(stderr, "[railopt] note: %s\n", SkippedNote(v).c_str());
  const std::string stop = StopReason(*recording->monitor, "");
  if (!stop.empty()) {
    v.note = "not verified: the search stopped (" + stop + "); `railopt resume` verifies";
  } else if (designs.empty()) {
    v.note = empty_note;
  } else {
    VerifyRound round = EvaluateDesigns(spec, design, designs, 0, RecordedVerification(*recording),
                                        options, recording);
    v.verified = std::move(round.designs);
    v.evaluated = round.evaluated;
    v.replayed = round.replayed;
    v.failed = round.failed;
    if (round.stopped) {
      v.note = "the verification stopped (" + StopReason(*recording->monitor, "") +
               ") before every design was evaluated; `railopt resume` evaluates the rest";
    }
  }
  v.verified_hypervolume = MarkVerifiedFront(v.objectives, v.reference_point, &v.verified);
  v.passed = std::count_if(v.verified.begin(), v.verified.end(),
                           [](const VerifiedDesign& d) { return d.passed; });
  StoreVerification(v, recording, result);
  SetVerification(result, std::move(v));
}

}  // namespace railopt::runner
