// The report of a ride-test study: the cases and their metrics, then for each
// run its Welch spectra with their chi-square confidence bands (read from
// DIR/NAME-psd.csv with its "# edof") and its 1/3-octave band rms against the
// ISO 2631 (1974) reduced-comfort boundaries (DIR/NAME-third_octave.csv).
#include <cmath>
#include <filesystem>

#include <railopt/core/units.h>
#include <railopt/runner/report/cases_section.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/report/page.h>
#include <railopt/runner/report/reevaluation.h>
#include <railopt/runner/study/output.h>
#include <railopt/signal/measured_psd.h>

namespace railopt::runner::report {
namespace {

namespace fs = std::filesystem;
using svg::Scale;
using svg::Series;

constexpr double kBandLevel = 0.95;

Series Line(const std::string& label, std::vector<double> x, std::vector<double> y,
            const std::string& color, double width, const std::string& dash = "") {
  Series s;
  s.label = label;
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = color;
  s.line_width = width;
  s.dash = dash;
  return s;
}

// One figure per channel: the PSD and its band.
void SpectraFigures(Page* page, const std::string& run, const signal::MeasuredPsd& psd) {
  for (const signal::Channel& channel : psd.channels) {
    const signal::ConfidenceBand band =
        signal::ChiSquareBand(channel.values, std::vector<double>{psd.edof}, kBandLevel);
    svg::PlotOptions o = page->FigureOptions(run + ": " + channel.column.quantity, "frequency (Hz)",
                                             "PSD (" + channel.column.unit + "²/Hz)", Size::kWide);
    o.x_scale = o.y_scale = Scale::kLog;
    svg::Plot plot(o);
    plot.Add(Line("95 % band", psd.frequency_hz, band.upper, "#7fa7c9", 1.0, "3 2"));
    plot.Add(Line("", psd.frequency_hz, band.lower, "#7fa7c9", 1.0, "3 2"));
    plot.Add(Line("Welch PSD", psd.frequency_hz, channel.values, svg::PaletteColor(0), 1.6));
    page->Figure(plot, "One-sided Welch PSD of " + channel.column.name + " with its " +
                           Fmt(100 * kBandLevel, 3) + " % chi-square band (" +
                           Fmt(psd.averages, 4) + " segments, " + Fmt(psd.edof, 4) +
                           " equivalent degrees of freedom per bin).");
  }
}

// The acceleration channels' band rms (in m/s^2) against the ISO curves.
void ThirdOctaveFigure(Page* page, const std::string& run, const Table& table) {
  const auto* centre = Column(table, "center_hz");
  if (centre == nullptr) return;
  svg::PlotOptions o = page->FigureOptions(run + ": 1/3-octave band rms", "frequency (Hz)",
                                           "band rms (m/s²)", Size::kWide);
  o.x_scale = o.y_scale = Scale::kLog;
  svg::Plot plot(o);
  size_t colour = 0;
  for (size_t c = 4; c < table.columns.size(); ++c) {
    const std::string& name = table.columns[c];
    std::string error;
    const auto column = signal::SplitColumnName(name, &error);
    if (name.starts_with("iso1974_rc_") || !column) continue;
    const double to_m_s2 = units::FromInternal(column->parsed.factor, "m/s^2");
    if (!(column->parsed.dimension == units::Parse("m/s^2", nullptr)->dimension)) continue;
    std::vector<double> y = table.data[c];
    for (double& v : y) v *= to_m_s2;
    Series bars = Line(column->quantity, *centre, std::move(y), svg::PaletteColor(colour++), 2.0);
    bars.kind = Series::Kind::kStep;
    plot.Add(std::move(bars));
  }
  const std::pair<const char*, const char*> curves[] = {
      {"iso1974_rc_1h_m/s^2", "ISO 2631 (1974) reduced comfort, 1 h"},
      {"iso1974_rc_2_5h_m/s^2", "reduced comfort, 2.5 h"},
      {"iso1974_rc_8h_m/s^2", "reduced comfort, 8 h"}};
  const char* dashes[] = {"", "7 3", "2 3"};
  for (size_t i = 0; i < std::size(curves); ++i) {
    if (const auto* y = Column(table, curves[i].first)) {
      plot.Add(Line(curves[i].second, *centre, *y, "#444444", 1.3, dashes[i]));
    }
  }
  if (colour == 0) return;  // no acceleration channel
  page->Figure(plot,
               "Band rms of each acceleration channel per 1/3-octave band (steps) against the "
               "ISO 2631 (1974) reduced-comfort boundaries for horizontal vibration (1-80 Hz).");
}

void SpectraSection(Page* page, const StudyFolder& f) {
  std::ostream& out = page->body();
  out << "<h2 id=\"spectra\">Spectra</h2>\n";
  for (const Design& d : f.result_cases) {
    const fs::path dir(f.directory);
    const fs::path psd_file = dir / SafeFileName(d.name + "-psd.csv");
    if (!fs::exists(psd_file)) {
      out << "<p class=\"dim\">" << Esc(d.name) << ": no " << Esc(psd_file.filename().string())
          << " in the folder.</p>\n";
      continue;
    }
    try {
      SpectraFigures(page, d.name, signal::ReadMeasuredPsdCsv(psd_file.string()));
    } catch (const UserError& error) {
      out << "<p class=\"bad\">" << Esc(error.what()) << "</p>\n";
    }
    if (auto table = ReadTableCsv(dir / SafeFileName(d.name + "-third_octave.csv"), "third_octave"))
      ThirdOctaveFigure(page, d.name, *table);
  }
}

class RideTestReport : public KindReport {
 public:
  void WriteSections(Page* page, const StudyFolder& f, const Selection&,
                     const ReportOptions&) const override {
    CasesSection(page, f);
    SpectraSection(page, f);
  }
  void NavLinks(std::ostream& html) const override {
    CasesNavLink(html);
    html << "<a href=\"#spectra\">spectra</a>";
  }
};

}  // namespace

std::unique_ptr<KindReport> MakeRideTestReport() { return std::make_unique<RideTestReport>(); }

}  // namespace railopt::runner::report
