#include "chosen_section.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include <railopt/runner/report/design_table.h>
#include <railopt/runner/report/reevaluation.h>
#include <railopt/runner/report/svg/svg_plot.h>

// Figures are described with C++20 designated initializers that name only the
// fields differing from svg::Series' defaults; GCC 12 flags every omitted field
// although each has a default member initializer.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace railopt::runner::report {
namespace {

using svg::Plot;
using svg::PlotOptions;
using svg::Scale;
using svg::Series;

// Spectra are plotted over the band a lateral-ride review looks at: the car-body
// modes (~0.5-2 Hz) up to the truck and actuator dynamics (tens of Hz).
constexpr double kPsdMinHz = 0.1, kPsdMaxHz = 100.0;
// Points per plotted time trace (min/max per bucket keeps the peaks).
constexpr size_t kTracePoints = 1500;

void PsdPlot(Page* page, const std::vector<Chosen>& chosen, const std::string& column,
             const std::string& title, const std::string& y_label, const std::string& caption) {
  std::vector<Series> lines;
  double peak = 0.0;
  for (size_t i = 0; i < chosen.size(); ++i) {
    const Table* t = FindTable(chosen[i].evaluation, "psd");
    if (t == nullptr) continue;
    const auto* f = Column(*t, "frequency_hz");
    const auto* y = Column(*t, column);
    if (f == nullptr || y == nullptr) continue;
    Series s{.label = chosen[i].role, .color = svg::PaletteColor(i)};
    for (size_t k = 0; k < f->size(); ++k) {
      if ((*f)[k] < kPsdMinHz || (*f)[k] > kPsdMaxHz) continue;
      s.x.push_back((*f)[k]);
      s.y.push_back((*y)[k]);
      if (std::isfinite((*y)[k])) peak = std::max(peak, (*y)[k]);
    }
    lines.push_back(std::move(s));
  }
  if (lines.empty()) return;
  if (!(peak > 0.0)) {  // a passive suspension has no actuator force
    page->body() << "<p class=\"dim\">" << Esc(title) << ": zero at every frequency.</p>\n";
    return;
  }
  PlotOptions o = page->FigureOptions(title, "frequency (Hz)", y_label, Size::kWide);
  o.x_scale = Scale::kLog;
  o.y_scale = Scale::kLog;
  o.x_min = kPsdMinHz;
  o.x_max = kPsdMaxHz;
  // Six decades under the peak: deeper notches (a transmission zero) would
  // squeeze the part of the spectrum that carries the rms into a sliver.
  if (peak > 0.0) {
    o.y_max = std::pow(10.0, std::ceil(std::log10(peak)));
    o.y_min = *o.y_max * 1e-6;
  }
  Plot plot(o);
  for (auto& s : lines) plot.Add(std::move(s));
  page->Figure(plot, caption);
}

void ThirdOctavePlot(Page* page, const std::vector<Chosen>& chosen, const std::string& column,
                     const std::string& title) {
  PlotOptions o = page->FigureOptions(title, "1/3-octave band centre frequency (Hz)",
                                      "band rms acceleration (g)", Size::kWide);
  o.x_scale = Scale::kLog;
  o.y_scale = Scale::kLog;
  o.x_min = 0.08;  // the bands of 0.1 to 40 Hz with their edges
  o.x_max = 50.0;
  Plot plot(o);
  const Table* iso = nullptr;
  for (size_t i = 0; i < chosen.size(); ++i) {
    const Table* t = FindTable(chosen[i].evaluation, "third_octave");
    if (t == nullptr) continue;
    iso = iso ? iso : t;
    const auto* c = Column(*t, "center_hz");
    const auto* y = Column(*t, column);
    if (c == nullptr || y == nullptr) continue;
    plot.Add({.label = chosen[i].role,
              .x = *c,
              .y = *y,
              .kind = Series::Kind::kStep,
              .color = svg::PaletteColor(i),
              .line_width = 2.0});
  }
  if (iso == nullptr) return;
  const auto* c = Column(*iso, "center_hz");
  const std::vector<std::tuple<std::string, std::string, std::string>> curves = {
      {"iso1974_rc_1h_g", "ISO 2631 (1974) reduced comfort, 1 h", "2 0"},
      {"iso1974_rc_2_5h_g", "reduced comfort, 2.5 h", "7 3"},
      {"iso1974_rc_8h_g", "reduced comfort, 8 h", "2 3"}};
  for (const auto& [name, label, dash] : curves) {
    const auto* y = Column(*iso, name);
    if (c == nullptr || y == nullptr) continue;
    // 0 marks bands outside the standard's 1-80 Hz: not plotted on a log axis.
    plot.Add({.label = label,
              .x = *c,
              .y = *y,
              .color = "#444444",
              .line_width = 1.3,
              .dash = dash == "2 0" ? "" : dash});
  }
  page->Figure(
      plot,
      "Band rms of the lateral acceleration in each 1/3-octave band (steps) against the "
      "ISO 2631 (1974) reduced-comfort boundaries for horizontal vibration, defined from 1 to "
      "80 Hz. A band above a curve exceeds that exposure time's boundary.");
}

// Min/max per bucket: a decimated trace keeps its peaks.
void Decimate(const std::vector<double>& x, const std::vector<double>& y, Series* s) {
  const size_t n = std::min(x.size(), y.size());
  if (n <= kTracePoints) {
    s->x.assign(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
    s->y.assign(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n));
    return;
  }
  const size_t buckets = kTracePoints / 2;
  for (size_t b = 0; b < buckets; ++b) {
    const size_t a = b * n / buckets, e = std::max(a + 1, (b + 1) * n / buckets);
    size_t lo = a, hi = a;
    for (size_t k = a; k < e; ++k) {
      if (y[k] < y[lo]) lo = k;
      if (y[k] > y[hi]) hi = k;
    }
    for (size_t k : {std::min(lo, hi), std::max(lo, hi)}) {
      s->x.push_back(x[k]);
      s->y.push_back(y[k]);
    }
  }
}

void TracePlots(Page* page, const Chosen& chosen, size_t color) {
  const Table* t = FindTable(chosen.evaluation, "trace");
  if (t == nullptr) return;
  const auto* time = Column(*t, "time_s");
  if (time == nullptr) return;
  struct Line {
    std::string column, label, dash;
    std::string color;
  };
  const std::string main = svg::PaletteColor(color);
  const std::vector<std::tuple<std::string, std::string, std::vector<Line>>> panels = {
      {"Force",
       "force (lb)",
       {{"desired_force_lb", "desired", "6 3", "#444444"}, {"force_lb", "actual", "", main}}},
      {"Stroke and displacements",
       "displacement (in)",
       {{"stroke_in", "stroke", "", main},
        {"truck_displacement_in", "truck", "5 3", "#888888"},
        {"carbody_displacement_in", "car body", "2 2", "#009E73"}}},
      {"Chamber pressures",
       "pressure (psia)",
       {{"pressure_a_psia", "chamber A", "", main},
        {"pressure_b_psia", "chamber B", "6 3", "#D55E00"}}},
      {"Valve effective area", "effective area (in²)", {{"aeff_in2", "A_eff", "", main}}},
  };
  for (const auto& [title, y_label, lines] : panels) {
    PlotOptions o =
        page->FigureOptions(title + " — " + chosen.role, "time (s)", y_label, Size::kWide);
    if (time->size() >= 2 && time->back() > time->front()) {  // the simulated span, no margin
      o.x_min = time->front();
      o.x_max = time->back();
    }
    Plot plot(o);
    for (const auto& line : lines) {
      const auto* y = Column(*t, line.column);
      if (y == nullptr) continue;
      Series s{.label = line.label, .color = line.color, .line_width = 1.4, .dash = line.dash};
      Decimate(*time, *y, &s);
      plot.Add(std::move(s));
    }
    if (plot.series_count() > 0) page->Figure(plot, "");
  }
}

void VehicleSpectra(Page* page, const std::vector<Chosen>& chosen) {
  std::ostream& out = page->body();
  out << "<h3>Lateral acceleration</h3>\n<div class=\"figs\">\n";
  PsdPlot(page, chosen, "front_accel_g2_hz", "Front passenger lateral acceleration PSD",
          "PSD (g²/Hz)",
          "One-sided PSD of the car-body lateral acceleration over the front truck.");
  PsdPlot(page, chosen, "rear_accel_g2_hz", "Rear passenger lateral acceleration PSD",
          "PSD (g²/Hz)", "One-sided PSD of the car-body lateral acceleration over the rear truck.");
  ThirdOctavePlot(page, chosen, "front_rms_g", "Front: 1/3-octave spectrum vs ISO 2631 (1974)");
  ThirdOctavePlot(page, chosen, "rear_rms_g", "Rear: 1/3-octave spectrum vs ISO 2631 (1974)");
  out << "</div>\n<h3>Suspension stroke and actuator force</h3>\n<div class=\"figs\">\n";
  PsdPlot(
      page, chosen, "front_stroke_in2_hz", "Front secondary stroke PSD", "PSD (in²/Hz)",
      "Relative lateral displacement car body - front truck (the bump-stop clearance uses it).");
  PsdPlot(page, chosen, "rear_stroke_in2_hz", "Rear secondary stroke PSD", "PSD (in²/Hz)", "");
  PsdPlot(page, chosen, "front_actuator_force_lb2_hz", "Front actuator force PSD", "PSD (lb²/Hz)",
          "");
  PsdPlot(page, chosen, "rear_actuator_force_lb2_hz", "Rear actuator force PSD", "PSD (lb²/Hz)",
          "");
  out << "</div>\n";
}

void PneumaticTraces(Page* page, const std::vector<Chosen>& chosen) {
  std::ostream& out = page->body();
  out << "<h3>Time traces</h3>\n";
  for (size_t i = 0; i < chosen.size(); ++i) {
    if (FindTable(chosen[i].evaluation, "trace") == nullptr) continue;
    out << "<h4>" << Esc(chosen[i].role) << " (" << Esc(chosen[i].design.name)
        << ")</h4>\n<div class=\"figs\">\n";
    TracePlots(page, chosen[i], i);
    out << "</div>\n";
  }
}

}  // namespace

void ChosenSection(Page* page, const StudyFolder& f, const std::vector<Chosen>& chosen) {
  std::ostream& out = page->body();
  const bool design_study = f.kind_report->design_study();
  out << "<h2 id=\"chosen\">" << (design_study ? "Chosen designs" : "Spectra and traces")
      << "</h2>\n";
  if (chosen.empty()) {
    out << "<p>No design to show (no successful evaluation).</p>\n";
    return;
  }
  std::vector<Design> rows;
  std::vector<std::string> roles;
  for (const auto& c : chosen) {
    rows.push_back(c.design);
    roles.push_back(c.role);
  }
  if (design_study) DesignTable(page, f, rows, roles);
  bool any_tables = false;
  for (const auto& c : chosen) any_tables = any_tables || c.has_tables;
  if (!any_tables) {
    out << "<p class=\"dim\">No spectra or traces: "
        << (design_study ? "the designs were not re-evaluated (model study unavailable) and " : "")
        << "the folder holds no table CSVs (`railopt run --traces` writes them).</p>\n";
    return;
  }
  if (!f.spectra_scenario.empty()) {
    out << "<p>Spectra and traces in the scenario " << Esc(f.spectra_scenario)
        << " (the study's first of its [[scenarios]]).</p>\n";
  }
  bool vehicle = false, pneumatic = false;
  for (const auto& c : chosen) {
    vehicle = vehicle || FindTable(c.evaluation, "psd") != nullptr;
    pneumatic = pneumatic || FindTable(c.evaluation, "trace") != nullptr;
  }
  if (vehicle) VehicleSpectra(page, chosen);
  if (pneumatic) PneumaticTraces(page, chosen);
}

}  // namespace railopt::runner::report
