// The report of a sweep study: the first key metric against the next ones,
// the design variables against the key metrics, the designs of lowest first
// key metric; chosen are the minima of two key metrics in different units.
#include <algorithm>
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

void SweepTradeoffs(Page* page, const StudyFolder& f, const std::vector<Chosen>& chosen) {
  if (f.key_metrics.size() < 2) return;
  std::ostream& out = page->body();
  out << "<h2 id=\"tradeoffs\">Trade-offs between key metrics</h2>\n<div class=\"figs\">\n";
  // The first key metric against the others, those in another unit first (a
  // front-against-rear acceleration plot says little about a trade-off).
  const std::string& y = f.key_metrics[0];
  std::vector<std::string> xs;
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t k = 1; k < f.key_metrics.size(); ++k) {
      const bool other_unit = SplitUnit(f.key_metrics[k]).unit != SplitUnit(y).unit;
      if (other_unit == (pass == 0) && xs.size() < 3) xs.push_back(f.key_metrics[k]);
    }
  }
  for (const auto& x : xs) {
    CloudPlot(page, f,
              {.title = ShortLabel(y) + " vs " + ShortLabel(x),
               .x_label = MetricLabel(x),
               .y_label = MetricLabel(y),
               .x_of = MetricOf(x),
               .y_of = MetricOf(y)},
              chosen);
  }
  out << "</div>\n";
}

// The `wanted` designs of lowest first key metric.
void LowestTable(Page* page, const StudyFolder& f, size_t wanted) {
  if (f.key_metrics.empty()) return;
  const std::string& metric = f.key_metrics[0];
  std::vector<const Design*> ok;
  for (const auto& d : f.all) {
    if (d.ok && std::isfinite(d.Metric(metric))) ok.push_back(&d);
  }
  std::sort(ok.begin(), ok.end(), [&](const Design* a, const Design* b) {
    return a->Metric(metric) < b->Metric(metric);
  });
  std::vector<Design> rows;
  for (size_t i = 0; i < std::min(wanted, ok.size()); ++i) rows.push_back(*ok[i]);
  BestTable(page, f, "Best designs by " + MetricLabel(metric), "", rows);
}

class SweepReport : public KindReport {
 public:
  bool design_study() const override { return true; }
  std::string feasible_label() const override { return "evaluations"; }

  Selection Select(const StudyFolder& f, const ReportOptions& options) const override {
    return {.front = {}, .chosen = ChooseSweepMinima(f, options.max_chosen)};
  }

  void WriteSections(Page* page, const StudyFolder& f, const Selection& s,
                     const ReportOptions& options) const override {
    SweepTradeoffs(page, f, s.chosen);
    std::vector<std::pair<std::string, ValueOf>> ys;
    for (const auto& m : f.key_metrics) {
      if (ys.size() >= 4) break;
      ys.emplace_back(MetricLabel(m), MetricOf(m));
    }
    VariablesSection(page, f, nullptr, s.chosen, ys, "the key metrics");
    LowestTable(page, f, static_cast<size_t>(options.table_rows));
  }

  void NavLinks(std::ostream& html) const override {
    html << "<a href=\"#variables\">variables</a><a href=\"#best\">best designs</a>";
  }
};

}  // namespace

std::unique_ptr<KindReport> MakeSweepReport() { return std::make_unique<SweepReport>(); }

}  // namespace railopt::runner::report
