// The report of an evaluate study (and of a kind without a section of its
// own): the cases and their metrics; the spectra and traces come from the
// table CSVs beside the result document.
#include <algorithm>

#include <railopt/runner/report/cases_section.h>
#include <railopt/runner/report/design_table.h>
#include <railopt/runner/report/kind_report.h>

namespace railopt::runner::report {

void CasesSection(Page* page, const StudyFolder& f) {
  std::ostream& out = page->body();
  out << "<h2 id=\"cases\">Cases</h2>\n";
  // The metrics a reproduce study compares with the thesis come first.
  std::vector<std::string> metrics;
  if (!f.doc.is_null() && f.doc.contains("expectations") && f.doc["expectations"].is_array()) {
    for (const auto& e : f.doc["expectations"]) {
      const std::string m = e.value("metric", std::string());
      if (!m.empty() && std::find(metrics.begin(), metrics.end(), m) == metrics.end()) {
        metrics.push_back(m);
      }
    }
  }
  for (const auto& d : f.result_cases) {
    for (const auto& [name, value] : d.metrics.items()) {
      if (std::find(metrics.begin(), metrics.end(), name) == metrics.end()) metrics.push_back(name);
    }
  }
  if (f.result_cases.size() == 1) {
    const Design& d = f.result_cases.front();
    out << "<p>status: <b>" << Esc(d.status) << "</b>"
        << (d.reason.empty() ? "" : " — " + Esc(d.reason))
        << "</p>\n<table><tr><th>metric</th><th>value</th><th>unit</th></tr>\n";
    for (const auto& [name, value] : d.metrics.items()) {
      const NamePart part = SplitUnit(name);
      out << "<tr><td><code>" << Esc(name) << "</code></td>" << MetricCell(&value) << "<td>"
          << Esc(part.unit) << "</td></tr>\n";
    }
    out << "</table>\n";
    return;
  }
  const size_t shown = std::min<size_t>(metrics.size(), 12);
  out << "<div class=\"scroll\"><table><tr><th>case</th><th>status</th>";
  for (size_t i = 0; i < shown; ++i) out << "<th>" << Esc(MetricLabel(metrics[i])) << "</th>";
  out << "</tr>\n";
  for (const auto& d : f.result_cases) {
    out << "<tr><td>" << Esc(d.name) << "</td><td class=\"" << (d.ok ? "good" : "bad") << "\">"
        << Esc(d.status) << "</td>";
    for (size_t i = 0; i < shown; ++i) out << MetricCell(d, metrics[i]);
    out << "</tr>\n";
  }
  out << "</table></div>\n";
  if (metrics.size() > shown) {
    out << "<p class=\"dim\">" << shown << " of " << metrics.size()
        << " metrics shown; every metric is in the result JSON and the metrics CSV.</p>\n";
  }
}

void CasesNavLink(std::ostream& html) { html << "<a href=\"#cases\">cases</a>"; }

namespace {

class EvaluateReport : public KindReport {
 public:
  void WriteSections(Page* page, const StudyFolder& f, const Selection&,
                     const ReportOptions&) const override {
    CasesSection(page, f);
  }
  void NavLinks(std::ostream& html) const override { CasesNavLink(html); }
};

}  // namespace

std::unique_ptr<KindReport> MakeEvaluateReport() { return std::make_unique<EvaluateReport>(); }

}  // namespace railopt::runner::report
