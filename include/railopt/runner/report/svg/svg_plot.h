// A small SVG plotting module for study reports (include/railopt/runner/report/report.h): axes with
// "nice" ticks on linear and log scales, line, scatter and step series, a legend
// that never covers the data, axis labels with units, point annotations and
// reference lines. The output is a standalone <svg> element (inline in HTML, no
// script, no external font or stylesheet); every number is in SVG user units
// (px at 100 % zoom).
//
//   svg::PlotOptions o;
//   o.title = "Front passenger";
//   o.x_label = "frequency (Hz)";
//   o.y_label = "PSD (g²/Hz)";
//   o.x_scale = o.y_scale = svg::Scale::kLog;
//   svg::Plot plot(o);
//   svg::Series s;
//   s.label = "best";
//   s.x = f;
//   s.y = psd;
//   plot.Add(s);
//   std::string figure = plot.Svg();
//
// The code: svg_ticks.cc (ticks, ranges, number text), svg_layout.cc (data
// extents, axis ranges, the plot frame), svg_axes.cc (grid, frame, ticks, axis
// labels), svg_series.cc (the data, reference lines, annotations),
// svg_legend.cc and svg_plot.cc (Plot::Svg putting the parts together).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace railopt::runner::svg {

enum class Scale { kLinear, kLog };

// Tick positions and their labels for one axis range.
struct Ticks {
  std::vector<double> major;        // labelled ticks, ascending, inside [lo, hi]
  std::vector<std::string> labels;  // one per major tick
  std::vector<double> minor;        // unlabelled ticks (log: 2..9 x 10^k)
  // Linear ticks of very large or small numbers are labelled as mantissas; the
  // axis label then carries this factor ("x10^-3"). 0: no factor.
  int exponent = 0;
};

// Heckbert's nice numbers: the 1, 2, 2.5 or 5 x 10^k closest to (round) or not
// below (!round) x > 0.
double NiceNumber(double x, bool round);

// About `target` (>= 2) ticks with a nice step covering [lo, hi] (lo < hi).
Ticks LinearTicks(double lo, double hi, int target = 6);
// Decade ticks 10^k in [lo, hi] (0 < lo < hi), with 2..9 x 10^k minor ticks; a
// range under two decades also labels 2 and 5 x 10^k; a range over eight decades
// labels every other decade.
Ticks LogTicks(double lo, double hi);
// The axis range a plot shows for data in [lo, hi]: linear widened to the nice
// step around it (and a degenerate range widened by 1 or 10 %), log widened to
// whole decades when that at most doubles the span, else by 5 % of a decade.
std::pair<double, double> AxisRange(double lo, double hi, Scale scale);

// "1.5", "0.002", "10⁻³": a tick value at the resolution of `step`.
std::string FormatTick(double value, double step);
// Text for an SVG or HTML text node / attribute: & < > " ' escaped.
std::string EscapeXml(const std::string& text);

// Okabe & Ito's colour-blind-safe palette, in an order that keeps neighbours
// distinguishable: blue, vermillion, bluish green, orange, reddish purple, sky
// blue, yellow, black.
const std::string& PaletteColor(size_t index);

enum class Marker { kNone, kCircle, kSquare, kTriangle, kDiamond, kCross };

struct Series {
  enum class Kind {
    kLine,     // polyline through the points (broken at non-finite points)
    kScatter,  // markers only
    kStep,     // 1/3-octave style: a horizontal bar over each band [x / r, x * r] at y
    kRugTop,   // a short vertical tick at each x along the top of the plot (y ignored):
               // designs that have no value on the y axis (failed evaluations)
  };
  std::string label;  // legend text (empty: not in the legend)
  std::vector<double> x, y;
  Kind kind = Kind::kLine;
  std::string color;  // CSS colour; empty: the next palette colour
  double line_width = 1.8;
  std::string dash;               // stroke-dasharray, e.g. "6 3"; empty: solid
  Marker marker = Marker::kNone;  // kScatter without a marker draws circles
  double marker_size = 3.5;       // radius-like size (px)
  bool filled = true;             // markers filled, or outlined only
  double opacity = 1.0;
  double band_ratio = 1.122462048309373;  // kStep: 2^(1/6), half a third-octave band
  // Optional tooltip per point (an SVG <title>, shown on hover; no script).
  std::vector<std::string> tooltips;
};

// A text label pointing at a data point (chosen designs on a front).
struct Annotation {
  double x = 0.0, y = 0.0;
  std::string text;
  std::string color = "#000000";
};

// A horizontal or vertical reference line over the whole plot (a constraint bound).
struct ReferenceLine {
  bool vertical = false;
  double value = 0.0;
  std::string label;
  std::string color = "#555555";
  std::string dash = "5 4";
};

// Ids of the SVG elements that must be unique within one HTML page (each plot's
// clip path). The page owns its counter: no state outlives a page, so the same
// folder reported twice in one process gives the same text.
class IdCounter {
 public:
  explicit IdCounter(std::string prefix) : prefix_(std::move(prefix)) {}
  std::string Next() { return prefix_ + std::to_string(++count_); }

 private:
  std::string prefix_;
  int count_ = 0;
};

struct PlotOptions {
  std::string title;
  std::string x_label;  // with the unit: "frequency (Hz)"
  std::string y_label;
  Scale x_scale = Scale::kLinear;
  Scale y_scale = Scale::kLinear;
  double width = 560.0;  // px, the whole figure
  double height = 380.0;
  // Fixed axis ranges (else from the data, see AxisRange).
  std::optional<double> x_min, x_max, y_min, y_max;
  // Unique id inside the page (for the clip path), drawn from the page's
  // IdCounter; empty: "plot", for a figure alone in its document.
  std::string id;
  // Footnote drawn under the x axis label (e.g. "3 failed designs not shown").
  std::string note;
};

class Plot {
 public:
  explicit Plot(PlotOptions options) : options_(std::move(options)) {}
  void Add(Series series);
  void Annotate(Annotation annotation) { annotations_.push_back(std::move(annotation)); }
  void AddReference(ReferenceLine line) { references_.push_back(std::move(line)); }
  size_t series_count() const { return series_.size(); }
  // The figure as one <svg> element. A plot without any finite data point (on
  // its scales) shows the axes frame and "no data".
  std::string Svg() const;

 private:
  PlotOptions options_;
  std::vector<Series> series_;
  std::vector<Annotation> annotations_;
  std::vector<ReferenceLine> references_;
};

}  // namespace railopt::runner::svg
