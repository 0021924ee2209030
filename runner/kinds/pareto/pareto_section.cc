// The report of a pareto study: the front over the cloud of every evaluation
// (2-D, with a detail on the front's extent, or the pairwise projections of
// three objectives), the design variables against the objectives, the designs
// on the front; the chosen designs are each objective's extreme and the knee.
#include <algorithm>
#include <array>
#include <cmath>

#include <railopt/runner/report/design_table.h>
#include <railopt/runner/report/figures.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/report/page.h>
#include <railopt/runner/report/report.h>
#include <railopt/runner/report/selection.h>
#include <railopt/runner/report/study_folder.h>

// Figures are described with C++20 designated initializers that name only the
// fields differing from the defaults; GCC 12 flags every omitted field although
// each has a default member initializer.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace railopt::runner::report {
namespace {

// When the cloud of evaluations is much wider than the front (early
// generations far off), a detail around the front itself.
void FrontDetail(Page* page, const StudyFolder& f, const Selection& s) {
  const std::vector<Design>& front = s.front;
  double fx0 = 1e300, fx1 = -1e300, fy0 = 1e300, fy1 = -1e300;
  double cx0 = 1e300, cx1 = -1e300, cy0 = 1e300, cy1 = -1e300;
  auto extend = [](double v, double* lo, double* hi) {
    if (!std::isfinite(v)) return;
    *lo = std::min(*lo, v);
    *hi = std::max(*hi, v);
  };
  for (const auto& d : front) {
    extend(f.goals[0].Of(d), &fx0, &fx1);
    extend(f.goals[1].Of(d), &fy0, &fy1);
  }
  for (const auto& d : f.all) {
    if (!d.ok) continue;
    extend(f.goals[0].Of(d), &cx0, &cx1);
    extend(f.goals[1].Of(d), &cy0, &cy1);
  }
  const double wx = fx1 - fx0, wy = fy1 - fy0;
  if (!(wx > 0.0 && wy > 0.0 && (wx < 0.4 * (cx1 - cx0) || wy < 0.4 * (cy1 - cy0)))) return;
  const std::array<double, 4> zoom = {fx0 - 0.12 * wx, fx1 + 0.12 * wx, fy0 - 0.12 * wy,
                                      fy1 + 0.12 * wy};
  CloudPlot(page, f,
            {.title = "Pareto front (detail)",
             .x_label = f.goals[0].label,
             .y_label = f.goals[1].label,
             .x_of = GoalOf(f.goals[0]),
             .y_of = GoalOf(f.goals[1]),
             .front = &front,
             .connect_front = true,
             .size = Size::kLarge,
             .caption = "The front's own extent, linear axes; evaluations outside it are clipped.",
             .zoom = zoom},
            s.chosen);
}

void FrontSection(Page* page, const StudyFolder& f, const Selection& s) {
  std::ostream& out = page->body();
  out << "<h2 id=\"front\">Pareto front</h2>\n";
  if (f.goals.size() < 2) {
    out << "<p class=\"warn\">The study's objectives are unknown (no <code>objectives</code> in "
           "the "
           "summary or the study file).</p>\n";
    return;
  }
  out << "<p>" << s.front.size() << " non-dominated feasible designs";
  if (f.summary.contains("hypervolume"))
    out << "; hypervolume " << Esc(JsonText(f.summary["hypervolume"]));
  out << ". Every objective is minimized: the front is the lower-left boundary of the cloud. "
         "Hover a point for its inputs and metrics.</p>\n<div class=\"figs\">\n";
  const bool pair = f.goals.size() == 2;
  for (size_t i = 0; i < f.goals.size(); ++i) {
    for (size_t j = i + 1; j < f.goals.size(); ++j) {
      CloudPlot(page, f,
                {.title = pair ? "Pareto front"
                               : "Projection: " + ShortLabel(f.goals[i].name) + " – " +
                                     ShortLabel(f.goals[j].name),
                 .x_label = f.goals[i].label,
                 .y_label = f.goals[j].label,
                 .x_of = GoalOf(f.goals[i]),
                 .y_of = GoalOf(f.goals[j]),
                 .front = &s.front,
                 .connect_front = pair,
                 .size = pair ? Size::kLarge : Size::kSmall},
                s.chosen);
    }
  }
  if (pair && s.front.size() >= 2) FrontDetail(page, f, s);
  out << "</div>\n";
}

// Up to `wanted` designs of the front, evenly spaced along the first objective.
void FrontTable(Page* page, const StudyFolder& f, const std::vector<Design>& front, size_t wanted) {
  std::vector<Design> rows;
  std::string note;
  if (front.size() <= wanted) {
    rows = front;
  } else {
    for (size_t i = 0; i < wanted; ++i)
      rows.push_back(front[i * (front.size() - 1) / (wanted - 1 > 0 ? wanted - 1 : 1)]);
    note = std::to_string(wanted) + " of " + std::to_string(front.size()) +
           " front designs, evenly spaced along the first objective.";
  }
  BestTable(page, f, "Designs on the front", note, rows);
}

class ParetoReport : public KindReport {
 public:
  bool design_study() const override { return true; }

  // The summary's objectives, else the study file's.
  void DefineGoals(StudyFolder* f) const override {
    std::vector<std::string> names;
    if (f->summary.contains("objectives") && f->summary["objectives"].is_array()) {
      for (const auto& n : f->summary["objectives"]) {
        if (n.is_string()) names.push_back(n.get<std::string>());
      }
    }
    if (names.empty()) names = f->objective_metrics;
    for (size_t i = 0; i < names.size(); ++i) {
      f->goals.push_back({names[i], MetricLabel(names[i]), static_cast<int>(i)});
    }
  }

  Selection Select(const StudyFolder& f, const ReportOptions& options) const override {
    Selection s;
    if (f.goals.size() >= 2) s.front = FrontDesigns(f);
    s.chosen = ChooseOnFront(f, s.front, options.max_chosen);
    return s;
  }

  void WriteSections(Page* page, const StudyFolder& f, const Selection& s,
                     const ReportOptions& options) const override {
    FrontSection(page, f, s);
    std::vector<std::pair<std::string, ValueOf>> ys;
    for (const auto& g : f.goals) ys.emplace_back(g.label, GoalOf(g));
    VariablesSection(page, f, &s.front, s.chosen, ys, "the objectives");
    FrontTable(page, f, s.front, static_cast<size_t>(options.table_rows));
  }

  void NavLinks(std::ostream& html) const override {
    html << "<a href=\"#front\">front</a>"
         << "<a href=\"#variables\">variables</a><a href=\"#best\">best designs</a>";
  }
};

}  // namespace

std::unique_ptr<KindReport> MakeParetoReport() { return std::make_unique<ParetoReport>(); }

}  // namespace railopt::runner::report
