// Kind "reproduce": a list of named cases, each a model study plus overrides,
// whose metrics are compared with thesis figures at stated tolerances.
#include <omp.h>
#include <toml++/toml.h>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include <railopt/runner/design/verify_study.h>
#include <railopt/runner/kinds/reproduce/figure_tally.h>
#include <railopt/runner/kinds/reproduce/reproduce_result.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/study/study_kind.h>
#include <railopt/runner/study/study_overrides.h>
#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {
namespace {

struct PlannedCase {
  std::string name;
  ResolvedModel resolved;
};

struct ReproduceSpec final : StudySpec {
  std::string report_file;
  std::vector<PlannedCase> cases;
  std::vector<Expectation> expectations;
  std::vector<NotAttempted> not_attempted;
};

bool HasMetric(const Model& model, const std::string& metric) {
  for (const auto& m : model.metric_names()) {
    if (m == metric) return true;
  }
  return false;
}

// `class`, and `ratio_to` or `reduction_from` (at most one); the reference
// case is checked once every case is known.
void ParseComparison(const std::string& path, const toml::table& row, const std::string& context,
                     Expectation* e) {
  if (const toml::node* node = row.get("class")) {
    const auto parsed = ParseFigureClass(node->value<std::string>().value_or(""));
    if (!parsed) {
      throw UserError(Where(path, *node), context + "class",
                      "expected \"thesis\", \"identity\", \"derived\" or \"diagnostic\"");
    }
    e->figure_class = *parsed;
  }
  const std::string ratio_to = GetString(path, row, "ratio_to", context, false);
  const std::string reduction_from = GetString(path, row, "reduction_from", context, false);
  if (!ratio_to.empty() && !reduction_from.empty()) {
    throw UserError(Where(path, row), context + "ratio_to",
                    "give ratio_to or reduction_from, not both");
  }
  if (!ratio_to.empty()) {
    e->comparison = Comparison::kRatio;
    e->reference_case = ratio_to;
  } else if (!reduction_from.empty()) {
    e->comparison = Comparison::kReductionPct;
    e->reference_case = reduction_from;
  }
}

Expectation ParseExpectation(const std::string& path, const toml::node& node,
                             const std::string& context, const PlannedCase& plan) {
  const auto* row = node.as_table();
  if (row == nullptr) throw UserError(Where(path, node), context, "expected a table");
  CheckKeys(path, *row, context,
            {"metric", "thesis", "tolerance_pct", "source", "reason", "reproduced", "figure",
             "class", "ratio_to", "reduction_from"});
  Expectation e;
  e.case_name = plan.name;
  e.metric = GetString(path, *row, "metric", context, true);
  if (!HasMetric(*plan.resolved.model, e.metric)) {
    throw UserError(Where(path, *row), context + "metric",
                    "model '" + std::string(plan.resolved.model->name()) + "' has no metric '" +
                        e.metric + "'");
  }
  RequireComputedMetric(*plan.resolved.model, plan.resolved.parameters, e.metric, "expected figure",
                        Where(path, *row), context + "metric", "case '" + plan.name + "'");
  e.thesis = GetNumber(path, *row, "thesis", context, true);
  e.tolerance_pct = GetNumber(path, *row, "tolerance_pct", context, true);
  e.source = GetString(path, *row, "source", context, true);
  e.reason = GetString(path, *row, "reason", context, true);
  if (const toml::node* reproduced = row->get("reproduced")) {
    const auto flag = reproduced->value<bool>();
    if (!flag)
      throw UserError(Where(path, *reproduced), context + "reproduced", "expected true or false");
    e.asserted = *flag;
  }
  e.figure = GetString(path, *row, "figure", context, false);
  ParseComparison(path, *row, context, &e);
  return e;
}

// One [[cases]] entry, resolved, with its expectations appended to `spec`.
void ParseCase(const std::string& path, const toml::node& node, size_t index,
               const RunOptions& options, std::set<std::string>* names, ReproduceSpec* spec) {
  const auto* entry = node.as_table();
  const std::string context = "cases[" + std::to_string(index) + "].";
  if (entry == nullptr) throw UserError(Where(path, node), context, "expected a table");
  CheckKeys(path, *entry, context, {"name", "model", "set", "expect"});
  const std::string name = GetString(path, *entry, "name", context, true);
  if (!names->insert(name).second) {
    throw UserError(Where(path, *entry), context + "name", "duplicate case name '" + name + "'");
  }
  const ModelStudy model_study =
      LoadModelStudy(RelativeTo(path, GetString(path, *entry, "model", context, true)));
  std::vector<Assignment> assignments;
  if (const toml::node* set = entry->get("set")) {
    assignments = InlineAssignments(path, *set, context + "set");
  }
  for (const auto& o : options.overrides) assignments.push_back(o);
  PlannedCase plan{name, Resolve(model_study, assignments)};
  if (const toml::node* expect = entry->get("expect")) {
    const auto* list = expect->as_array();
    if (list == nullptr)
      throw UserError(Where(path, *expect), context + "expect", "expected an array");
    for (size_t j = 0; j < list->size(); ++j) {
      spec->expectations.push_back(
          ParseExpectation(path, (*list)[j], context + "expect[" + std::to_string(j) + "].", plan));
    }
  }
  spec->cases.push_back(std::move(plan));
}

// Every ratio_to / reduction_from names a case that reports the row's metric.
void CheckReferences(const std::string& path, const ReproduceSpec& spec) {
  for (const auto& e : spec.expectations) {
    if (e.reference_case.empty()) continue;
    const PlannedCase* reference = nullptr;
    for (const auto& plan : spec.cases) {
      if (plan.name == e.reference_case) reference = &plan;
    }
    const std::string key = "cases '" + e.case_name + "' expect " + e.metric;
    if (reference == nullptr) {
      throw UserError(SourceLocation{path, 0}, key,
                      "reference case '" + e.reference_case + "' is not a case of this study");
    }
    if (!HasMetric(*reference->resolved.model, e.metric)) {
      throw UserError(SourceLocation{path, 0}, key,
                      "reference case '" + e.reference_case + "' has no metric '" + e.metric + "'");
    }
    RequireComputedMetric(*reference->resolved.model, reference->resolved.parameters, e.metric,
                          "reference figure", SourceLocation{path, 0}, key,
                          "case '" + e.reference_case + "'");
  }
}

// A thesis figure is either reproduced (its rows asserted) or not (every row
// `reproduced = false`): an alternative that does not reproduce it is a
// diagnostic row.
void CheckFigures(const std::string& path, const std::vector<Expectation>& rows) {
  std::map<std::string, std::pair<bool, bool>> asserted_and_not;
  for (const auto& e : rows) {
    if (e.figure_class != FigureClass::kThesis) continue;
    auto& [yes, no] = asserted_and_not[FigureId(e)];
    (e.asserted ? yes : no) = true;
    if (yes && no) {
      throw UserError(SourceLocation{path, 0}, "figure '" + FigureId(e) + "'",
                      "has rows both asserted and `reproduced = false`; mark the alternative "
                      "rows class = \"diagnostic\"");
    }
  }
}

std::vector<NotAttempted> ParseNotAttempted(const std::string& path, const toml::node& node) {
  const auto* list = node.as_array();
  if (list == nullptr) throw UserError(Where(path, node), "not_attempted", "expected an array");
  std::vector<NotAttempted> entries;
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string context = "not_attempted[" + std::to_string(i) + "].";
    const auto* entry = (*list)[i].as_table();
    if (entry == nullptr) throw UserError(Where(path, (*list)[i]), context, "expected a table");
    CheckKeys(path, *entry, context, {"source", "figure", "reason"});
    entries.push_back({GetString(path, *entry, "source", context, true),
                       GetString(path, *entry, "figure", context, true),
                       GetString(path, *entry, "reason", context, true)});
  }
  return entries;
}

// The metric of the named case; NaN when it failed or lacks it.
double CaseMetric(const std::vector<CaseResult>& cases, const std::string& name,
                  const std::string& metric) {
  for (const auto& c : cases) {
    if (c.name != name || !c.evaluation.ok()) continue;
    if (const double* value = c.evaluation.metrics.Find(metric)) return *value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

class ReproduceKind final : public TypedStudyKind<ReproduceSpec> {
 public:
  std::string_view name() const override { return "reproduce"; }
  std::string_view description() const override {
    return "model cases compared with thesis figures at stated tolerances";
  }

  std::unique_ptr<StudySpec> Parse(const StudySource& source,
                                   const RunOptions& options) const override {
    const std::string& path = source.path;
    const toml::table root = ParseStudyRoot(source, options);
    RejectVerify(path, root, name());
    CheckKeys(path, root, "", {"study", "cases", "not_attempted"});
    const toml::table& study = *root["study"].as_table();
    CheckKeys(path, study, "study.", {"kind", "title", "output", "name", "description"});
    auto spec = std::make_unique<ReproduceSpec>();
    spec->title = GetString(path, study, "title", "study.", false);
    spec->name = GetString(path, study, "name", "study.", false);
    if (spec->name.empty()) spec->name = std::filesystem::path(path).stem().string();
    spec->report_file = GetString(path, study, "output", "study.", false);
    if (spec->report_file.empty()) spec->report_file = spec->name + ".md";
    const auto* cases = root["cases"].as_array();
    if (cases == nullptr || cases->empty()) {
      throw UserError(SourceLocation{path, 0}, "cases", "a reproduce study needs [[cases]]");
    }
    // Every case is resolved first: all bad input is reported before any evaluation.
    std::set<std::string> names;
    for (size_t i = 0; i < cases->size(); ++i) {
      ParseCase(path, (*cases)[i], i, options, &names, spec.get());
    }
    CheckReferences(path, *spec);
    CheckFigures(path, spec->expectations);
    if (const toml::node* skipped = root.get("not_attempted")) {
      spec->not_attempted = ParseNotAttempted(path, *skipped);
    }
    return spec;
  }

  StudyResult RunSpec(const ReproduceSpec& spec, const RunOptions& options) const override {
    StudyResult result;
    auto rows = std::make_shared<ReproduceResult>();
    rows->report_file = spec.report_file;
    rows->expectations = spec.expectations;
    result.cases.resize(spec.cases.size());
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
    // Each case owns its model instance, so cases run in parallel whatever the
    // model's thread safety, except models that refuse all concurrency.
    bool all_threadable = true;
    for (const auto& plan : spec.cases) {
      all_threadable =
          all_threadable && plan.resolved.model->thread_safety() != ThreadSafety::kNone;
    }
    const int n = static_cast<int>(spec.cases.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(all_threadable ? threads : 1)
    for (int i = 0; i < n; ++i) {
      const auto& plan = spec.cases[static_cast<size_t>(i)];
      result.cases[static_cast<size_t>(i)] = EvaluateCase(plan.name, plan.resolved, options);
    }
    for (auto& e : rows->expectations) {
      const double reference =
          e.reference_case.empty() ? 0.0 : CaseMetric(result.cases, e.reference_case, e.metric);
      e.computed =
          CombinedValue(e.comparison, CaseMetric(result.cases, e.case_name, e.metric), reference);
    }
    rows->not_attempted = spec.not_attempted;
    result.kind_result = std::move(rows);
    return result;
  }

  std::unique_ptr<report::KindReport> MakeReport() const override {
    return report::MakeReproduceReport();
  }
};

}  // namespace

RAILOPT_REGISTER_STUDY_KIND(ReproduceKind);

}  // namespace railopt::runner
