// The report of a sensitivity study: its inputs, then per metric a bar chart
// of the Sobol indices (first order and total, with their bootstrap
// intervals as whiskers) or of the Morris mu* and sigma, and the metrics'
// statistics under the inputs' distributions. Everything is read from the
// study's summary (include/railopt/runner/kinds/sensitivity/sensitivity_study.h).
#include <algorithm>
#include <cmath>
#include <sstream>

#include <railopt/runner/report/cases_section.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/report/page.h>
#include <railopt/runner/report/study_folder.h>
#include <railopt/runner/report/svg/svg_plot.h>
#include <railopt/runner/report/text.h>

namespace railopt::runner::report {
namespace {

// Charts shown; further metrics are in the tables only.
constexpr size_t kMaxCharts = 16;

double NumberOf(const nlohmann::json& v) { return v.is_number() ? v.get<double>() : std::nan(""); }

// j[key], or null when j is no object or has no such key (a summary written
// by another version).
const nlohmann::json& At(const nlohmann::json& j, const std::string& key) {
  static const nlohmann::json kNull;
  if (!j.is_object()) return kNull;
  const auto it = j.find(key);
  return it == j.end() ? kNull : *it;
}

// One bar of a chart: its value and interval (NaN: none).
struct Bar {
  double value = std::nan(""), lower = std::nan(""), upper = std::nan("");
};
struct BarRow {
  std::string label;
  std::vector<Bar> bars;  // one per series
};

// A horizontal bar chart, one row per input and one bar per series, with the
// intervals as whiskers: a standalone <svg> like the plots' (svg_plot.h).
std::string BarChart(const std::string& title, const std::vector<std::string>& series,
                     const std::vector<BarRow>& rows, const std::string& x_label) {
  constexpr double kWidth = 584, kLeft = 190, kRight = 20, kTop = 44, kRowHeight = 30;
  const double height = kTop + kRowHeight * static_cast<double>(rows.size()) + 46;
  double lo = 0.0, hi = 0.0;
  for (const auto& row : rows) {
    for (const auto& bar : row.bars) {
      for (double v : {bar.value, bar.lower, bar.upper}) {
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
      }
    }
  }
  if (!(hi > lo)) hi = lo + 1.0;
  const auto range = svg::AxisRange(lo, hi, svg::Scale::kLinear);
  const svg::Ticks ticks = svg::LinearTicks(range.first, range.second);
  const double plot_width = kWidth - kLeft - kRight;
  auto x_of = [&](double v) {
    return kLeft + (v - range.first) / (range.second - range.first) * plot_width;
  };
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << kWidth << " " << height
      << "\" font-family=\"sans-serif\" font-size=\"11\">\n<text x=\"" << kWidth / 2
      << "\" y=\"16\" text-anchor=\"middle\" font-size=\"13\">" << svg::EscapeXml(title)
      << "</text>\n";
  for (size_t s = 0; s < series.size(); ++s) {  // legend
    const double x = kLeft + 130.0 * static_cast<double>(s);
    svg << "<rect x=\"" << x << "\" y=\"24\" width=\"12\" height=\"10\" fill=\""
        << svg::PaletteColor(s) << "\"/><text x=\"" << x + 16 << "\" y=\"33\">"
        << svg::EscapeXml(series[s]) << "</text>\n";
  }
  const double bottom = kTop + kRowHeight * static_cast<double>(rows.size());
  for (size_t t = 0; t < ticks.major.size(); ++t) {
    const double x = x_of(ticks.major[t]);
    svg << "<line x1=\"" << x << "\" y1=\"" << kTop << "\" x2=\"" << x << "\" y2=\"" << bottom
        << "\" stroke=\"#e2e6ea\"/><text x=\"" << x << "\" y=\"" << bottom + 14
        << "\" text-anchor=\"middle\">" << svg::EscapeXml(ticks.labels[t]) << "</text>\n";
  }
  svg << "<line x1=\"" << x_of(0.0) << "\" y1=\"" << kTop << "\" x2=\"" << x_of(0.0) << "\" y2=\""
      << bottom << "\" stroke=\"#555\"/>\n";
  const double bar_height =
      (kRowHeight - 8) / static_cast<double>(std::max<size_t>(series.size(), 1));
  for (size_t r = 0; r < rows.size(); ++r) {
    const double y0 = kTop + kRowHeight * static_cast<double>(r) + 4;
    svg << "<text x=\"" << kLeft - 6 << "\" y=\"" << y0 + kRowHeight / 2
        << "\" text-anchor=\"end\">" << svg::EscapeXml(rows[r].label) << "</text>\n";
    for (size_t s = 0; s < rows[r].bars.size(); ++s) {
      const Bar& bar = rows[r].bars[s];
      if (!std::isfinite(bar.value)) continue;
      const double y = y0 + bar_height * static_cast<double>(s);
      const double x0 = x_of(std::min(0.0, bar.value)), x1 = x_of(std::max(0.0, bar.value));
      svg << "<rect x=\"" << x0 << "\" y=\"" << y << "\" width=\"" << std::max(x1 - x0, 0.5)
          << "\" height=\"" << bar_height - 2 << "\" fill=\"" << svg::PaletteColor(s)
          << "\"><title>"
          << svg::EscapeXml(rows[r].label + ", " + series[s] + ": " + Fmt(bar.value, 4))
          << "</title></rect>\n";
      if (std::isfinite(bar.lower) && std::isfinite(bar.upper)) {
        const double ym = y + (bar_height - 2) / 2;
        svg << "<line x1=\"" << x_of(bar.lower) << "\" y1=\"" << ym << "\" x2=\"" << x_of(bar.upper)
            << "\" y2=\"" << ym << "\" stroke=\"#000\" stroke-width=\"1.2\"/>\n";
      }
    }
  }
  svg << "<text x=\"" << kLeft + plot_width / 2 << "\" y=\"" << bottom + 32
      << "\" text-anchor=\"middle\">" << svg::EscapeXml(x_label) << "</text>\n</svg>";
  return svg.str();
}

Bar BarOf(const nlohmann::json& value, const nlohmann::json& ci) {
  Bar bar;
  bar.value = NumberOf(value);
  if (ci.is_array() && ci.size() == 2) {
    bar.lower = NumberOf(ci[0]);
    bar.upper = NumberOf(ci[1]);
  }
  return bar;
}

std::string IntervalText(const nlohmann::json& ci) {
  if (!ci.is_array() || ci.size() != 2) return "–";
  // Appended, not "[" + ...: GCC 12's -Wrestrict misreads the operator+ chain.
  std::string text = "[";
  text.append(Fmt(NumberOf(ci[0]), 3)).append(", ").append(Fmt(NumberOf(ci[1]), 3)).append("]");
  return text;
}

void InputsTable(std::ostream& out, const nlohmann::json& inputs) {
  out << "<h2 id=\"inputs\">Uncertain inputs</h2>\n<table>\n<tr><th>key</th><th>distribution</th>"
         "<th>parameters</th></tr>\n";
  for (const auto& in : inputs) {
    std::string parameters;
    for (const auto& [name, value] : in.items()) {
      if (name == "key" || name == "distribution") continue;
      parameters += (parameters.empty() ? "" : ", ") + name + " = " + JsonText(value);
    }
    out << "<tr><td>" << Esc(JsonText(At(in, "key"))) << "</td><td>"
        << Esc(JsonText(At(in, "distribution"))) << "</td><td>" << Esc(parameters)
        << "</td></tr>\n";
  }
  out << "</table>\n";
}

void SobolSection(std::ostream& out, const nlohmann::json& indices) {
  out << "<h2 id=\"indices\">Sobol indices</h2>\n<p>First-order index: the share of the metric's "
         "variance an input explains alone; total index: with all its interactions. Whiskers: "
         "bootstrap intervals.</p>\n<div class=\"figs\">\n";
  size_t charts = 0;
  std::ostringstream tables;
  for (const auto& [metric, by_key] : indices.items()) {
    std::vector<BarRow> rows;
    tables << "<h3>" << Esc(MetricLabel(metric)) << "</h3>\n<table>\n<tr><th>input</th><th>first"
           << "</th><th>interval</th><th>total</th><th>interval</th></tr>\n";
    for (const auto& [key, index] : by_key.items()) {
      rows.push_back({key,
                      {BarOf(At(index, "first"), At(index, "first_ci")),
                       BarOf(At(index, "total"), At(index, "total_ci"))}});
      tables << "<tr><td>" << Esc(key) << "</td><td>" << Fmt(NumberOf(At(index, "first")), 4)
             << "</td><td>" << IntervalText(At(index, "first_ci")) << "</td><td>"
             << Fmt(NumberOf(At(index, "total")), 4) << "</td><td>"
             << IntervalText(At(index, "total_ci")) << "</td></tr>\n";
    }
    tables << "</table>\n";
    const bool defined = !rows.empty() && std::isfinite(rows.front().bars.front().value);
    if (defined && charts++ < kMaxCharts) {
      out << "<figure>"
          << BarChart(MetricLabel(metric), {"first order", "total"}, rows, "Sobol index")
          << "<figcaption>" << Esc(MetricLabel(metric)) << "</figcaption></figure>\n";
    }
  }
  out << "</div>\n" << tables.str();
}

void MorrisSection(std::ostream& out, const nlohmann::json& effects) {
  out << "<h2 id=\"indices\">Morris elementary effects</h2>\n<p>mu*: the mean size of an "
         "input's effect over its range (per unit of its probability range); sigma: its spread, "
         "from interactions or nonlinearity. Whiskers: bootstrap intervals of mu*.</p>\n"
         "<div class=\"figs\">\n";
  size_t charts = 0;
  for (const auto& [metric, by_key] : effects.items()) {
    std::vector<BarRow> rows;
    for (const auto& [key, e] : by_key.items()) {
      rows.push_back(
          {key, {BarOf(At(e, "mu_star"), At(e, "mu_star_ci")), BarOf(At(e, "sigma"), nullptr)}});
    }
    if (charts++ < kMaxCharts) {
      out << "<figure>"
          << BarChart(MetricLabel(metric), {"mu*", "sigma"}, rows, MetricLabel(metric))
          << "<figcaption>" << Esc(MetricLabel(metric)) << "</figcaption></figure>\n";
    }
  }
  out << "</div>\n";
}

void StatisticsTable(std::ostream& out, const nlohmann::json& summary) {
  if (!summary.contains("mean")) return;
  out << "<h2 id=\"uncertainty\">Metrics under the inputs' distributions</h2>\n<table>\n<tr>"
         "<th>metric</th><th>mean</th><th>std</th><th>5 %</th><th>50 %</th><th>95 %</th></tr>\n";
  for (const auto& [metric, mean] : summary["mean"].items()) {
    const auto& q = At(At(summary, "quantiles"), metric);
    out << "<tr><td>" << Esc(MetricLabel(metric)) << "</td><td>" << Fmt(NumberOf(mean), 5)
        << "</td><td>" << Fmt(NumberOf(At(At(summary, "std"), metric)), 4) << "</td><td>"
        << Fmt(NumberOf(At(q, "5")), 5) << "</td><td>" << Fmt(NumberOf(At(q, "50")), 5)
        << "</td><td>" << Fmt(NumberOf(At(q, "95")), 5) << "</td></tr>\n";
  }
  out << "</table>\n";
}

class SensitivityReport : public KindReport {
 public:
  void WriteSections(Page* page, const StudyFolder& f, const Selection&,
                     const ReportOptions&) const override {
    std::ostream& out = page->body();
    if (f.summary.contains("inputs")) InputsTable(out, At(f.summary, "inputs"));
    if (f.summary.contains("indices")) SobolSection(out, At(f.summary, "indices"));
    if (f.summary.contains("elementary_effects"))
      MorrisSection(out, At(f.summary, "elementary_effects"));
    if (!f.summary.contains("indices") && !f.summary.contains("elementary_effects")) {
      const auto& message = At(f.summary, "message");
      out << "<p class=\"dim\">No estimates: "
          << Esc(message.is_null() ? std::string("the study has not finished") : JsonText(message))
          << "</p>\n";
    }
    StatisticsTable(out, f.summary);
    CasesSection(page, f);
  }
  void NavLinks(std::ostream& html) const override {
    html << "<a href=\"#inputs\">inputs</a><a href=\"#indices\">indices</a>"
            "<a href=\"#uncertainty\">uncertainty</a>";
    CasesNavLink(html);
  }
};

}  // namespace

std::unique_ptr<KindReport> MakeSensitivityReport() {
  return std::make_unique<SensitivityReport>();
}

}  // namespace railopt::runner::report
