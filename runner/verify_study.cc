#include <railopt/runner/verify_study.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include <railopt/optim/batch_evaluator.h>
#include <railopt/optim/model_problem.h>
#include <railopt/runner/recording_problem.h>
#include <railopt/runner/toml_util.h>

namespace railopt::runner {
namespace {

// The verify model must have every design variable, with its bounds valid.
void CheckVariables(const std::string& path, const toml::node& where, const VerifySpec& spec,
                    const DesignStudy& design, const ParameterSchema& schema) {
  const std::string& file = spec.model_study.path;
  for (const auto& v : design.space.variables()) {
    if (schema.Find(v.key) == nullptr) {
      throw UserError(Where(path, where), "verify.model",
                      "verify model " + file + " (model " + spec.model_study.model_name +
                          ") has no key '" + v.key + "', a design variable of this study");
    }
  }
  try {
    design.space.Validate(schema);
  } catch (const UserError& error) {
    throw UserError(Where(path, where), "verify.model",
                    "verify model " + file + ": " + std::string(error.what()));
  }
}

// The design study's set and --set that the verify model knows; the others
// are listed in spec->skipped_keys.
void FilterSet(const DesignStudy& design, const ParameterSchema& schema, VerifySpec* spec) {
  for (const auto& assignment : design.set) {
    if (schema.Find(assignment.key) != nullptr) {
      spec->set.push_back(assignment);
    } else if (std::find(spec->skipped_keys.begin(), spec->skipped_keys.end(), assignment.key) ==
               spec->skipped_keys.end()) {
      spec->skipped_keys.push_back(assignment.key);
    }
  }
}

// A resumed study's verified designs, by their exact point, for replay.
std::map<std::string, RecordedCase> RecordedVerification(CaseRecorder* recorder) {
  std::map<std::string, RecordedCase> replay;
  if (recorder == nullptr) return replay;
  const auto text = recorder->State("verification");
  if (!text) return replay;
  const Verification recorded = VerificationFromJson(nlohmann::json::parse(*text, nullptr, false));
  for (const auto& d : recorded.verified) {
    if (!d.evaluated) continue;
    RecordedCase c;
    c.point = d.point;
    c.inputs = d.inputs;
    c.status = d.verify.status;
    c.reason = d.verify.reason;
    c.metrics = d.verify.metrics;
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

// The verification of `designs` from the batch's results.
void FillVerified(const DesignStudy& design, const std::vector<DesignToVerify>& designs,
                  const std::vector<optim::FitnessResult>& results, Verification* v) {
  for (size_t i = 0; i < designs.size(); ++i) {
    VerifiedDesign d;
    d.role = designs[i].role;
    d.point = designs[i].point;
    const std::vector<double> values = design.space.FromUnit(d.point);
    for (size_t k = 0; k < values.size(); ++k)
      d.inputs.emplace_back(design.space.variables()[k].key, values[k]);
    d.search = designs[i].search.metrics;
    const optim::FitnessResult& r = results[i];
    d.evaluated = r.evaluated;
    if (r.ok) {
      d.verify.metrics = r.metrics;
    } else {
      d.verify = Evaluation::Failure(r.status, r.reason);
    }
    v->verified.push_back(std::move(d));
  }
}

// Evaluates the designs' points on the verify model as one batch, under the
// study's stop request and what is left of its wall-time budget.
std::vector<optim::FitnessResult> EvaluateOnVerifyModel(
    const VerifySpec& spec, const DesignStudy& design, const std::vector<DesignToVerify>& designs,
    const RunOptions& options, StudyRecording* recording, Verification* v) {
  ResolvedModel resolved = Resolve(spec.model_study, spec.set);
  v->verify_model = std::string(resolved.model->name());
  const auto problem = optim::ModelProblem::MetricsOnly(std::move(resolved.model),
                                                        resolved.parameters, design.space);
  StudyMonitor monitor;
  monitor.replay = RecordedVerification(recording->recorder.get());
  monitor.expected_total = static_cast<long>(designs.size());
  monitor.show_progress = options.show_progress;
  monitor.start = recording->monitor->start;
  monitor.max_wall_time_s = recording->monitor->max_wall_time_s;
  if (options.show_progress) {
    std::fprintf(stderr, "[railopt] verifying %zu designs on %s (model %s)\n", designs.size(),
                 spec.model_file.c_str(), v->verify_model.c_str());
  }
  RecordingProblem recorded(problem->Clone(), &design.space, &monitor);
  std::vector<std::vector<double>> points;
  for (const auto& d : designs) points.push_back(d.point);
  auto results = optim::BatchEvaluator(recorded, options.threads).Evaluate(points);
  v->evaluated = monitor.evaluated.load();
  v->replayed = monitor.replayed.load();
  v->failed = 0;
  for (const auto& r : results) {
    if (r.evaluated && !r.ok) ++v->failed;
  }
  if (monitor.budget_spent) recording->monitor->budget_spent = true;
  return results;
}

}  // namespace

std::optional<VerifySpec> ParseVerify(const std::string& path, const toml::table& root,
                                      const DesignStudy& design, bool has_front) {
  const toml::node* node = root.get("verify");
  if (node == nullptr) return std::nullopt;
  const auto* table = node->as_table();
  if (table == nullptr) throw UserError(Where(path, *node), "verify", "expected a [verify] table");
  CheckKeys(path, *table, "verify.", {"model", "designs"});
  VerifySpec spec;
  spec.model_file = GetString(path, *table, "model", "verify.", true);
  spec.designs = GetChoice<VerifySpec::Designs>(path, *table, "designs", "verify.", "best",
                                                {{"best", VerifySpec::Designs::kBest},
                                                 {"knee", VerifySpec::Designs::kKnee},
                                                 {"front", VerifySpec::Designs::kFront}});
  spec.designs_text = GetString(path, *table, "designs", "verify.", false, "best");
  if (spec.designs == VerifySpec::Designs::kKnee && !has_front) {
    throw UserError(Where(path, *table->get("designs")), "verify.designs",
                    "\"knee\" is the knee of a Pareto front; an optimize study has one optimum "
                    "(use \"best\")");
  }
  const toml::node& model_node = *table->get("model");
  const std::string model_path = RelativeTo(path, spec.model_file);
  std::error_code error;
  if (!std::filesystem::is_regular_file(model_path, error)) {
    throw UserError(Where(path, model_node), "verify.model",
                    "model study not found: " + model_path);
  }
  spec.model_study = LoadModelStudy(model_path);
  const ResolvedModel plain = Resolve(spec.model_study, {});
  const ParameterSchema& schema = plain.model->schema();
  CheckVariables(path, model_node, spec, design, schema);
  FilterSet(design, schema, &spec);
  Resolve(spec.model_study, spec.set);  // the values, checked before anything runs
  return spec;
}

void RejectVerify(const std::string& path, const toml::table& root, std::string_view kind) {
  if (const toml::node* node = root.get("verify")) {
    throw UserError(Where(path, *node), "verify",
                    "[verify] checks the designs an optimize or pareto study found; a " +
                        std::string(kind) + " study has none");
  }
}

std::vector<DesignToVerify> FrontDesignsToVerify(const optim::ParetoFront& front,
                                                 const std::vector<std::string>& objectives,
                                                 VerifySpec::Designs designs) {
  std::vector<DesignToVerify> chosen;
  if (!front.feasible || front.empty()) return chosen;
  switch (designs) {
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
      for (size_t i = 0; i < front.size(); ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "front-%03zu", i);
        AddDesign(name, front, i, &chosen);
      }
      break;
  }
  return chosen;
}

void VerifyDesigns(const VerifySpec& spec, const DesignStudy& design,
                   const std::vector<DesignToVerify>& designs, const std::string& empty_note,
                   const RunOptions& options, StudyRecording* recording, StudyResult* result) {
  Verification v;
  v.model_file = spec.model_file;
  v.designs = spec.designs_text;
  v.search_model = design.model_study.model_name;
  v.verify_model = spec.model_study.model_name;
  v.skipped_keys = spec.skipped_keys;
  if (!v.skipped_keys.empty()) std::fprintf(stderr, "[railopt] note: %s\n", SkippedNote(v).c_str());
  const std::string stop = StopReason(*recording->monitor, "");
  if (!stop.empty()) {
    v.note = "not verified: the search stopped (" + stop + "); `railopt resume` verifies";
  } else if (designs.empty()) {
    v.note = empty_note;
  } else {
    const auto results = EvaluateOnVerifyModel(spec, design, designs, options, recording, &v);
    FillVerified(design, designs, results, &v);
    if (optim::BatchEvaluator::AnySkipped(results)) {
      v.note = "the verification stopped (" + StopReason(*recording->monitor, "") +
               ") before every design was evaluated; `railopt resume` evaluates the rest";
    }
  }
  try {
    if (recording->recorder) recording->recorder->SetState("verification", ToJson(v).dump());
  } catch (const UserError& error) {
    std::fprintf(stderr, "[railopt] error: %s\n", error.what());
    result->recorder_error = error.what();
  }
  result->verification = std::move(v);
}

}  // namespace railopt::runner
