// The legend of a plot: rows of entries above the plot area, so that it never
// covers the data (svg_parts.h).
#include <algorithm>

#include "svg_parts.h"

namespace railopt::runner::svg::detail {

Legend LayoutLegend(const std::vector<Series>& series, double available) {
  Legend legend;
  for (const auto& s : series) {
    if (!s.label.empty())
      legend.entries.push_back({&s, 30.0 + TextWidth(s.label, kTickFontPx) + 14.0});
  }
  legend.rows.resize(1);
  double used = 0.0;
  for (size_t i = 0; i < legend.entries.size(); ++i) {
    const LegendEntry& entry = legend.entries[i];
    if (used + entry.width > available && !legend.rows.back().empty()) {
      legend.rows.emplace_back();
      used = 0.0;
    }
    legend.rows.back().push_back(i);
    used += entry.width;
  }
  return legend;
}

namespace {

// The sample of one series: its line (or rug tick), its marker.
void DrawSample(std::ostream& out, const Series& s, double lx, double cy) {
  if (s.kind == Series::Kind::kRugTop) {
    out << "<line x1=\"" << Num(lx + 12) << "\" y1=\"" << Num(cy - 5) << "\" x2=\"" << Num(lx + 12)
        << "\" y2=\"" << Num(cy + 5) << "\" stroke=\"" << s.color << "\" stroke-width=\""
        << Num(s.line_width) << "\"/>";
  } else if (s.kind != Series::Kind::kScatter) {
    out << "<line x1=\"" << Num(lx) << "\" y1=\"" << Num(cy) << "\" x2=\"" << Num(lx + 24)
        << "\" y2=\"" << Num(cy) << "\" stroke=\"" << s.color << "\" stroke-width=\""
        << Num(std::max(s.line_width, 1.5)) << "\"";
    if (!s.dash.empty()) out << " stroke-dasharray=\"" << s.dash << "\"";
    out << "/>";
  }
  if (s.kind != Series::Kind::kRugTop &&
      (s.kind == Series::Kind::kScatter || s.marker != Marker::kNone)) {
    out << MarkerSvg(s.marker == Marker::kNone ? Marker::kCircle : s.marker, lx + 12, cy,
                     std::min(s.marker_size + 0.5, 5.0), s.color, s.filled, 1.0)
        << "/>";
  }
}

}  // namespace

void DrawLegend(std::ostream& out, const Frame& frame, const Legend& legend) {
  if (legend.entries.empty()) return;
  out << "<g font-size=\"" << Num(kTickFontPx) << "\" fill=\"#222\">";
  double ly = legend.top + 11.0;
  for (const auto& row : legend.rows) {
    double lx = frame.left;
    for (size_t index : row) {
      const LegendEntry& entry = legend.entries[index];
      const Series& s = *entry.series;
      const double cy = ly - 0.35 * kTickFontPx;
      DrawSample(out, s, lx, cy);
      out << "<text x=\"" << Num(lx + 30) << "\" y=\"" << Num(ly) << "\">" << EscapeXml(s.label)
          << "</text>";
      lx += entry.width;
    }
    ly += 16.0;
  }
  out << "</g>";
}

}  // namespace railopt::runner::svg::detail
