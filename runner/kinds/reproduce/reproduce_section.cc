// The report of a reproduce study: the cases and their metrics, then the
// thesis-against-computed table of the result document's expectations.
#include <railopt/runner/report/cases_section.h>
#include <railopt/runner/report/design_table.h>
#include <railopt/runner/report/kind_report.h>

namespace railopt::runner::report {
namespace {

void ExpectationsSection(Page* page, const StudyFolder& f) {
  if (f.doc.is_null() || !f.doc.contains("expectations") || !f.doc["expectations"].is_array())
    return;
  std::ostream& out = page->body();
  const auto& rows = f.doc["expectations"];
  std::string headline;
  if (f.doc.contains("figures") && f.doc["figures"].is_object()) {
    headline = f.doc["figures"].value("headline", std::string());
  }
  out << "<h2 id=\"thesis\">Thesis against computed</h2>\n<p><b>" << Esc(headline)
      << "</b>. Difference = (computed − thesis) / thesis. Rows sharing a figure id compare "
         "one printed figure; identities, derived figures and diagnostics are not counted.</p>\n"
      << "<div "
         "class=\"scroll\"><table><tr><th>case</th><th>compared</th><th>thesis</th>"
         "<th>computed</th><th>difference</th><th>tolerance</th><th>status</th><th>class</th>"
         "<th>source</th><th>reason</th></tr>\n";
  for (const auto& e : rows) {
    // runner::RowStatus, as the result document records it; a document
    // written before rows had a status or a class has asserted and within.
    std::string status = e.value("status", std::string());
    if (status.empty()) {
      status = !e.value("asserted", true) ? "not reproduced"
                                          : (e.value("within", false) ? "ok" : "OUTSIDE");
    }
    auto number = [&](const char* key) {
      return e.contains(key) && e[key].is_number() ? e[key].get<double>() : kNaN;
    };
    out << "<tr><td>" << Esc(e.value("case", std::string())) << "</td><td>"
        << Esc(e.value("compared", e.value("metric", std::string()))) << "</td>"
        << Cell(number("thesis")) << Cell(number("computed")) << "<td class=\"num\">"
        << Esc(Fmt(number("difference_pct"), 3)) << " %</td><td class=\"num\">"
        << Esc(Fmt(number("tolerance_pct"), 3)) << " %</td><td class=\""
        << (status == "ok" ? "good" : (status == "OUTSIDE" ? "bad" : "dim")) << "\">" << Esc(status)
        << "</td><td>" << Esc(e.value("class", std::string("thesis"))) << "</td><td>"
        << Esc(e.value("source", std::string())) << "</td><td class=\"reason\">"
        << Esc(e.value("reason", std::string())) << "</td></tr>\n";
  }
  out << "</table></div>\n";
}

class ReproduceReport : public KindReport {
 public:
  // Each case names its own model study.
  void WriteSections(Page* page, const StudyFolder& f, const Selection&,
                     const ReportOptions&) const override {
    CasesSection(page, f);
    ExpectationsSection(page, f);
  }
  void NavLinks(std::ostream& html) const override { CasesNavLink(html); }
};

}  // namespace

std::unique_ptr<KindReport> MakeReproduceReport() { return std::make_unique<ReproduceReport>(); }

}  // namespace railopt::runner::report
