// The report of an optimize study: the weighted objective against the
// evaluation count with the best feasible value so far, the objective's
// metrics against each constrained metric, the design variables against the
// objective and key metrics, the optimizer's answer and each start's best.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <railopt/runner/report/design_table.h>
#include <railopt/runner/report/figures.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/report/page.h>
#include <railopt/runner/report/report.h>
#include <railopt/runner/report/selection.h>
#include <railopt/runner/report/study_folder.h>
#include <railopt/runner/report/svg/svg_plot.h>

namespace railopt::runner::report {
namespace {

// Every evaluation in the order the optimizer asked for it, and the best
// feasible objective so far as a staircase.
void SearchHistory(Page* page, const StudyFolder& f) {
  std::vector<double> ys;
  for (const auto& d : f.all) ys.push_back(d.objective);
  svg::PlotOptions o = page->FigureOptions("Objective during the search", "evaluation",
                                           "objective (weighted sum)", Size::kWide);
  o.y_scale = WantLog(ys) ? svg::Scale::kLog : svg::Scale::kLinear;
  o.x_min = 0.0;
  svg::Plot plot(o);
  // Members set one by one: designated initializers that leave fields at their
  // defaults trip GCC 12's -Wmissing-field-initializers.
  svg::Series feasible;
  feasible.label = "feasible";
  feasible.kind = svg::Series::Kind::kScatter;
  feasible.color = kFeasibleColor;
  feasible.marker_size = 2.4;
  svg::Series infeasible;
  infeasible.label = "infeasible";
  infeasible.kind = svg::Series::Kind::kScatter;
  infeasible.color = kInfeasibleColor;
  infeasible.marker = svg::Marker::kTriangle;
  infeasible.marker_size = 2.6;
  infeasible.filled = false;
  svg::Series failed;
  failed.label = "failed";
  failed.kind = svg::Series::Kind::kRugTop;
  failed.color = kFailedColor;
  failed.line_width = 1.2;
  svg::Series best;
  best.label = "best feasible so far";
  best.color = kChosenColor;
  best.line_width = 1.6;
  double so_far = std::numeric_limits<double>::infinity();
  double last = 0.0;  // the last evaluation's number
  for (size_t i = 0; i < f.all.size(); ++i) {
    const Design& d = f.all[i];
    // The evaluation's number: its case id (above the report's cloud cap
    // f.all holds a sample of the evaluations, in id order).
    const double n = static_cast<double>(d.id > 0 ? d.id : static_cast<std::int64_t>(i + 1));
    last = std::max(last, n);
    if (!d.ok || !std::isfinite(d.objective)) {
      failed.x.push_back(n);
      continue;
    }
    (d.feasible ? feasible : infeasible).x.push_back(n);
    (d.feasible ? feasible : infeasible).y.push_back(d.objective);
    if (d.feasible && d.objective < so_far) {
      if (std::isfinite(so_far)) {
        best.x.push_back(n);
        best.y.push_back(so_far);
      }
      so_far = d.objective;
      best.x.push_back(n);
      best.y.push_back(so_far);
    }
  }
  if (std::isfinite(so_far)) {
    best.x.push_back(std::max(last, static_cast<double>(f.tally.evaluations)));
    best.y.push_back(so_far);
  }
  for (svg::Series* s : {&feasible, &infeasible, &failed, &best}) {
    if (!s->x.empty()) plot.Add(std::move(*s));
  }
  page->Figure(plot,
               "Each evaluation in the order the optimizer asked for it (all multi-starts "
               "in sequence); the black line is the best feasible objective found so far.");
}

// The objective's metrics against each constrained metric, with the bound.
void ConstraintTradeoffs(Page* page, const StudyFolder& f, const std::vector<Chosen>& chosen) {
  int count = 0;
  for (const auto& term : f.objective_terms) {
    for (const auto& c : f.constraints) {
      if (term.empty() || ++count > 4) break;
      svg::ReferenceLine bound{.vertical = true,
                               .value = c.bound,
                               .label = (c.is_max ? "max " : "min ") + Fmt(c.bound, 4)};
      CloudPlot(page, f,
                {.title = ShortLabel(term) + " vs " + ShortLabel(c.metric),
                 .x_label = MetricLabel(c.metric),
                 .y_label = MetricLabel(term),
                 .x_of = MetricOf(c.metric),
                 .y_of = MetricOf(term),
                 .size = Size::kWide,
                 .caption = "Trade-off between the objective's metric and a constrained metric; "
                            "the dashed line is the constraint bound.",
                 .references = {bound},
                 .zoom = std::nullopt},
                chosen);
    }
  }
}

class OptimizeReport : public KindReport {
 public:
  bool design_study() const override { return true; }
  bool objective_column() const override { return true; }

  void DefineGoals(StudyFolder* f) const override {
    f->goals.push_back({"objective", "objective (weighted sum)", -1});
  }
  // The weighted objective is no metric: its terms' metrics lead.
  std::vector<std::string> GoalMetrics(const StudyFolder& f) const override {
    std::vector<std::string> metrics = KindReport::GoalMetrics(f);
    metrics.insert(metrics.end(), f.objective_terms.begin(), f.objective_terms.end());
    return metrics;
  }

  Selection Select(const StudyFolder& f, const ReportOptions& options) const override {
    return {.front = {}, .chosen = ChooseOptimum(f, options.max_chosen)};
  }

  void WriteSections(Page* page, const StudyFolder& f, const Selection& s,
                     const ReportOptions&) const override {
    page->body() << "<h2 id=\"convergence\">Search history</h2>\n<div class=\"figs\">\n";
    SearchHistory(page, f);
    ConstraintTradeoffs(page, f, s.chosen);
    page->body() << "</div>\n";
    std::vector<std::pair<std::string, ValueOf>> ys;
    for (const auto& g : f.goals) ys.emplace_back(g.label, GoalOf(g));
    for (const auto& m : f.key_metrics) {
      if (ys.size() >= 4) break;
      ys.emplace_back(MetricLabel(m), MetricOf(m));
    }
    VariablesSection(page, f, nullptr, s.chosen, ys, "the objectives");
    // The result document's cases: best, then each start's best.
    BestTable(page, f, "Best designs",
              "The optimizer's answer (best) and the best design of each start.", f.result_cases);
  }

  void NavLinks(std::ostream& html) const override {
    html << "<a href=\"#convergence\">search</a>"
         << "<a href=\"#variables\">variables</a><a href=\"#best\">best designs</a>";
  }
};

}  // namespace

std::unique_ptr<KindReport> MakeOptimizeReport() { return std::make_unique<OptimizeReport>(); }

}  // namespace railopt::runner::report
