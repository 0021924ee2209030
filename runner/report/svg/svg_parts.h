// The parts Plot::Svg (svg_plot.h) is drawn from, internal to the plotting
// module: text metrics and number text, the data extents, the axes, the frame
// the data map into, and one function per layer of the figure.
#pragma once

#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include <railopt/runner/report/svg/svg_plot.h>

namespace railopt::runner::svg::detail {

// Text metrics of the report's sans-serif font at the sizes used here (DejaVu
// Sans / Arial average advance ~0.58 em); used only to lay out margins and the
// legend, so an estimate is enough.
constexpr double kTickFontPx = 11.0;
constexpr double kLabelFontPx = 12.0;
constexpr double kTitleFontPx = 13.5;
constexpr double kCharEm = 0.58;

double TextWidth(const std::string& text, double font_px);
// A coordinate at two decimals, trailing zeros dropped.
std::string Num(double v);
// "⁻³" for -3.
std::string Superscript(int k);

inline double Transform(double v, Scale scale) { return scale == Scale::kLog ? std::log10(v) : v; }
inline bool Plottable(double v, Scale scale) {
  return std::isfinite(v) && (scale == Scale::kLinear || v > 0.0);
}

// The data's extents on each axis's scale (a step series spans its bands).
struct Extents {
  double x_lo = 0.0, x_hi = 0.0, y_lo = 0.0, y_hi = 0.0;
  bool has_data = false;
  bool any_scatter = false;
};
Extents DataExtents(const std::vector<Series>& series, const std::vector<ReferenceLine>& references,
                    const PlotOptions& options);

// The ranges shown and their ticks.
struct Axes {
  double xa = 0.0, xb = 1.0, ya = 0.0, yb = 1.0;
  Ticks xt, yt;
};
Axes ChooseAxes(Extents extents, const PlotOptions& options);

// The legend's entries in rows above the plot area.
struct LegendEntry {
  const Series* series;
  double width;
};
struct Legend {
  std::vector<LegendEntry> entries;
  std::vector<std::vector<size_t>> rows;  // indices into entries
  double top = 0.0;                       // of the first row
};
// Entries of the labelled series, broken into rows of `available` px.
Legend LayoutLegend(const std::vector<Series>& series, double available);

// Where the plot area sits in the figure and how values map into it.
struct Frame {
  double left = 0.0, top = 0.0, pw = 0.0, ph = 0.0;
  double ta = 0.0, tb = 1.0, ua = 0.0, ub = 1.0;  // the ranges on the transformed scales
  Scale x_scale = Scale::kLinear, y_scale = Scale::kLinear;
  double X(double v) const { return left + (Transform(v, x_scale) - ta) / (tb - ta) * pw; }
  double Y(double v) const { return top + ph - (Transform(v, y_scale) - ua) / (ub - ua) * ph; }
};
// Lays out title, legend rows (into *legend), plot area, tick labels, axis
// label and note.
Frame LayoutFrame(const PlotOptions& options, const Axes& axes, const std::vector<Series>& series,
                  Legend* legend);

// The layers, in drawing order.
void DrawHeader(std::ostream& out, const PlotOptions& options, const Frame& frame,
                const std::string& id);
void DrawGrid(std::ostream& out, const Frame& frame, const Axes& axes);
void DrawReferences(std::ostream& out, const Frame& frame,
                    const std::vector<ReferenceLine>& references);
void DrawSeries(std::ostream& out, const Frame& frame, const Series& series);
void DrawReferenceLabels(std::ostream& out, const Frame& frame,
                         const std::vector<ReferenceLine>& references);
void DrawAnnotations(std::ostream& out, const Frame& frame,
                     const std::vector<Annotation>& annotations);
void DrawFrameAndTicks(std::ostream& out, const Frame& frame, const Axes& axes);
void DrawAxisLabels(std::ostream& out, const PlotOptions& options, const Frame& frame,
                    const Axes& axes);
void DrawLegend(std::ostream& out, const Frame& frame, const Legend& legend);

// One marker's outline as path data (a subpath: markers of one series can
// share a path).
std::string MarkerPath(Marker marker, double x, double y, double size);
// A series of more markers than this, none with a tooltip, draws them as one
// path (one element for the browser, not one a marker).
inline constexpr size_t kMergedMarkers = 3000;
bool MergedMarkers(const Series& s);
// One marker's element without its end ("/>", or ">" + title + end tag).
std::string MarkerSvg(Marker marker, double x, double y, double size, const std::string& color,
                      bool filled, double opacity);

}  // namespace railopt::runner::svg::detail
