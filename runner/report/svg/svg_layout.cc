// Where a plot's data lie, the ranges its axes show and the frame the data map
// into (svg_parts.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include "svg_parts.h"

namespace railopt::runner::svg::detail {

namespace {

void Widen(double v, double* lo, double* hi) {
  *lo = std::min(*lo, v);
  *hi = std::max(*hi, v);
}

}  // namespace

Extents DataExtents(const std::vector<Series>& series, const std::vector<ReferenceLine>& references,
                    const PlotOptions& o) {
  Extents e;
  e.x_lo = std::numeric_limits<double>::infinity(), e.x_hi = -e.x_lo;
  e.y_lo = e.x_lo, e.y_hi = -e.x_lo;
  for (const auto& s : series) {
    e.any_scatter = e.any_scatter || s.kind == Series::Kind::kScatter;
    if (s.kind == Series::Kind::kRugTop) {
      for (double v : s.x) {
        if (Plottable(v, o.x_scale)) Widen(v, &e.x_lo, &e.x_hi);
      }
      continue;
    }
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!Plottable(s.x[i], o.x_scale) || !Plottable(s.y[i], o.y_scale)) continue;
      const double left = s.kind == Series::Kind::kStep ? s.x[i] / s.band_ratio : s.x[i];
      const double right = s.kind == Series::Kind::kStep ? s.x[i] * s.band_ratio : s.x[i];
      e.x_lo = std::min(e.x_lo, left);
      e.x_hi = std::max(e.x_hi, right);
      Widen(s.y[i], &e.y_lo, &e.y_hi);
    }
  }
  for (const auto& r : references) {
    if (!Plottable(r.value, r.vertical ? o.x_scale : o.y_scale)) continue;
    if (r.vertical) {
      Widen(r.value, &e.x_lo, &e.x_hi);
    } else {
      Widen(r.value, &e.y_lo, &e.y_hi);
    }
  }
  e.has_data = e.x_lo <= e.x_hi && e.y_lo <= e.y_hi;
  if (!e.has_data) {
    e.x_lo = 0.0, e.x_hi = 1.0, e.y_lo = 0.0, e.y_hi = 1.0;
  }
  return e;
}

Axes ChooseAxes(Extents e, const PlotOptions& o) {
  // Scatter points sit off the frame: pad 3 % of the span before rounding.
  auto pad = [&](double* lo, double* hi, Scale scale) {
    if (!e.any_scatter || !(*hi > *lo)) return;
    if (scale == Scale::kLinear) {
      const double p = 0.03 * (*hi - *lo);
      *lo -= p;
      *hi += p;
    } else {
      const double p = std::pow(*hi / *lo, 0.03);
      *lo /= p;
      *hi *= p;
    }
  };
  pad(&e.x_lo, &e.x_hi, o.x_scale);
  pad(&e.y_lo, &e.y_hi, o.y_scale);
  // A padded linear scatter axis keeps its padded range (rounding it out to the
  // next nice step as well would leave up to a step of empty margin).
  auto range = [&](double lo, double hi, Scale scale) {
    if (e.any_scatter && scale == Scale::kLinear && hi > lo) return std::make_pair(lo, hi);
    return AxisRange(lo, hi, scale);
  };
  Axes a;
  std::tie(a.xa, a.xb) = range(e.x_lo, e.x_hi, o.x_scale);
  std::tie(a.ya, a.yb) = range(e.y_lo, e.y_hi, o.y_scale);
  if (o.x_min) a.xa = *o.x_min;
  if (o.x_max) a.xb = *o.x_max;
  if (o.y_min) a.ya = *o.y_min;
  if (o.y_max) a.yb = *o.y_max;
  a.xt = o.x_scale == Scale::kLog ? LogTicks(a.xa, a.xb) : LinearTicks(a.xa, a.xb, 6);
  a.yt = o.y_scale == Scale::kLog ? LogTicks(a.ya, a.yb) : LinearTicks(a.ya, a.yb, 6);
  return a;
}

Frame LayoutFrame(const PlotOptions& o, const Axes& axes, const std::vector<Series>& series,
                  Legend* legend) {
  double y_tick_width = 0.0;
  for (const auto& label : axes.yt.labels)
    y_tick_width = std::max(y_tick_width, TextWidth(label, kTickFontPx));
  Frame f;
  f.left = 14.0 + kLabelFontPx + 8.0 + y_tick_width + 8.0;
  const double right = 16.0;
  f.top = 8.0 + (o.title.empty() ? 0.0 : kTitleFontPx + 8.0);
  *legend = LayoutLegend(series, o.width - f.left - right);
  legend->top = f.top;
  if (!legend->entries.empty()) f.top += 16.0 * static_cast<double>(legend->rows.size()) + 4.0;
  f.top += 6.0;
  const double bottom =
      6.0 + kTickFontPx + 8.0 + kLabelFontPx + 10.0 + (o.note.empty() ? 0.0 : 16.0);
  f.pw = std::max(40.0, o.width - f.left - right);
  f.ph = std::max(40.0, o.height - f.top - bottom);
  f.ta = Transform(axes.xa, o.x_scale), f.tb = Transform(axes.xb, o.x_scale);
  f.ua = Transform(axes.ya, o.y_scale), f.ub = Transform(axes.yb, o.y_scale);
  f.x_scale = o.x_scale;
  f.y_scale = o.y_scale;
  return f;
}

}  // namespace railopt::runner::svg::detail
