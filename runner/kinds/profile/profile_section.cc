// The report of a profile study: the cases' metrics, then per profile the
// conicity (eq 2.3.1) and contact-angle constant (eq 2.3.2) against the shift
// amplitude they are fitted over (DIR/NAME-linearization.csv), the stated
// amplitude marked.
#include <cmath>
#include <filesystem>

#include <railopt/runner/report/cases_section.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/report/page.h>
#include <railopt/runner/report/reevaluation.h>
#include <railopt/runner/study/output.h>

namespace railopt::runner::report {
namespace {

namespace fs = std::filesystem;

void LinearizationFigure(Page* page, const Design& d, const Table& table, const std::string& column,
                         const std::string& label) {
  const auto* amplitude = Column(table, "amplitude_in");
  const auto* value = Column(table, column);
  if (amplitude == nullptr || value == nullptr) return;
  bool any = false;
  for (double v : *value) any |= std::isfinite(v);
  if (!any) return;  // no contact angles in the profile
  svg::PlotOptions o =
      page->FigureOptions(d.name + ": " + label, "shift amplitude (in)", label, Size::kWide);
  svg::Plot plot(o);
  svg::Series s;
  s.label = label + ", fitted over -A .. +A";
  s.x = *amplitude;
  s.y = *value;
  s.marker = svg::Marker::kCircle;
  plot.Add(std::move(s));
  svg::ReferenceLine stated;
  stated.vertical = true;
  stated.value = d.Metric("amplitude_in");
  stated.label = "stated amplitude";
  plot.AddReference(stated);
  page->Figure(plot, "The " + label + " of " + d.name +
                         " by least squares over shifts -A .. +A, against A. Beyond the tread "
                         "(about 0.46 in on the thesis' profile) the flange root raises it.");
}

void LinearizationSection(Page* page, const StudyFolder& f) {
  page->body() << "<h2 id=\"linearization\">Conicity against amplitude</h2>\n";
  for (const Design& d : f.result_cases) {
    const fs::path file = fs::path(f.directory) / SafeFileName(d.name + "-linearization.csv");
    const auto table = ReadTableCsv(file, "linearization");
    if (!table) {
      page->body() << "<p class=\"dim\">" << Esc(d.name) << ": no " << Esc(file.filename().string())
                   << " in the folder.</p>\n";
      continue;
    }
    LinearizationFigure(page, d, *table, "conicity", "effective conicity");
    LinearizationFigure(page, d, *table, "contact_angle_constant", "contact-angle constant");
  }
}

class ProfileReport : public KindReport {
 public:
  void WriteSections(Page* page, const StudyFolder& f, const Selection&,
                     const ReportOptions&) const override {
    CasesSection(page, f);
    LinearizationSection(page, f);
  }
  void NavLinks(std::ostream& html) const override {
    CasesNavLink(html);
    html << "<a href=\"#linearization\">conicity</a>";
  }
};

}  // namespace

std::unique_ptr<KindReport> MakeProfileReport() { return std::make_unique<ProfileReport>(); }

}  // namespace railopt::runner::report
