// What a plot shows inside its frame: reference lines, the series (lines,
// steps, markers, rug ticks), the labels of reference lines and annotations
// (svg_parts.h).
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "svg_parts.h"

namespace railopt::runner::svg::detail {

std::string MarkerPath(Marker marker, double x, double y, double size) {
  std::ostringstream out;
  switch (marker) {
    case Marker::kNone:
    case Marker::kCircle:  // two half arcs
      out << "M" << Num(x - size) << " " << Num(y) << "a" << Num(size) << " " << Num(size)
          << " 0 1 0 " << Num(2 * size) << " 0a" << Num(size) << " " << Num(size) << " 0 1 0 "
          << Num(-2 * size) << " 0Z";
      break;
    case Marker::kSquare: {
      const double h = 0.9 * size;
      out << "M" << Num(x - h) << " " << Num(y - h) << "h" << Num(2 * h) << "v" << Num(2 * h) << "h"
          << Num(-2 * h) << "Z";
      break;
    }
    case Marker::kTriangle: {
      const double h = 1.2 * size;
      out << "M" << Num(x) << " " << Num(y - h) << "L" << Num(x + h) << " " << Num(y + 0.8 * h)
          << "L" << Num(x - h) << " " << Num(y + 0.8 * h) << "Z";
      break;
    }
    case Marker::kDiamond: {
      const double h = 1.3 * size;
      out << "M" << Num(x) << " " << Num(y - h) << "L" << Num(x + h) << " " << Num(y) << "L"
          << Num(x) << " " << Num(y + h) << "L" << Num(x - h) << " " << Num(y) << "Z";
      break;
    }
    case Marker::kCross: {
      const double h = size;
      out << "M" << Num(x - h) << " " << Num(y - h) << "L" << Num(x + h) << " " << Num(y + h) << "M"
          << Num(x - h) << " " << Num(y + h) << "L" << Num(x + h) << " " << Num(y - h);
      break;
    }
  }
  return out.str();
}

bool MergedMarkers(const Series& s) {
  if (std::min(s.x.size(), s.y.size()) <= kMergedMarkers) return false;
  return std::all_of(s.tooltips.begin(), s.tooltips.end(),
                     [](const std::string& t) { return t.empty(); });
}

std::string MarkerSvg(Marker marker, double x, double y, double size, const std::string& color,
                      bool filled, double opacity) {
  std::ostringstream out;
  const std::string fill = filled ? color : "#ffffff";
  const std::string style = " fill=\"" + fill + "\" stroke=\"" + color + "\" stroke-width=\"1.2\"" +
                            (opacity < 1.0 ? " fill-opacity=\"" + Num(opacity) + "\"" : "");
  switch (marker) {
    case Marker::kNone:
    case Marker::kCircle:
      out << "<circle cx=\"" << Num(x) << "\" cy=\"" << Num(y) << "\" r=\"" << Num(size) << "\""
          << style;
      break;
    case Marker::kSquare: {
      const double h = 0.9 * size;
      out << "<rect x=\"" << Num(x - h) << "\" y=\"" << Num(y - h) << "\" width=\"" << Num(2 * h)
          << "\" height=\"" << Num(2 * h) << "\"" << style;
      break;
    }
    case Marker::kTriangle:
    case Marker::kDiamond:
      out << "<path d=\"" << MarkerPath(marker, x, y, size) << "\"" << style;
      break;
    case Marker::kCross:
      out << "<path d=\"" << MarkerPath(marker, x, y, size) << "\" fill=\"none\" stroke=\"" << color
          << "\" stroke-width=\"1.6\"";
      break;
  }
  return out.str();
}

void DrawReferences(std::ostream& out, const Frame& f,
                    const std::vector<ReferenceLine>& references) {
  for (const auto& r : references) {
    if (!Plottable(r.value, r.vertical ? f.x_scale : f.y_scale)) continue;
    if (r.vertical) {
      out << "<line x1=\"" << Num(f.X(r.value)) << "\" y1=\"" << Num(f.top) << "\" x2=\""
          << Num(f.X(r.value)) << "\" y2=\"" << Num(f.top + f.ph) << "\"";
    } else {
      out << "<line x1=\"" << Num(f.left) << "\" y1=\"" << Num(f.Y(r.value)) << "\" x2=\""
          << Num(f.left + f.pw) << "\" y2=\"" << Num(f.Y(r.value)) << "\"";
    }
    out << " stroke=\"" << r.color << "\" stroke-width=\"1.3\" stroke-dasharray=\"" << r.dash
        << "\"/>";
  }
}

namespace {

void DrawRug(std::ostream& out, const Frame& f, const Series& s) {
  std::ostringstream d;
  for (double v : s.x) {
    if (Plottable(v, f.x_scale)) d << "M" << Num(f.X(v)) << " " << Num(f.top) << "v10";
  }
  out << "<path d=\"" << d.str() << "\" stroke=\"" << s.color << "\" stroke-width=\""
      << Num(s.line_width) << "\"/>";
}

// A line through the points, or a step over each band; broken at points off
// the scales.
void DrawPath(std::ostream& out, const Frame& f, const Series& s, const std::string& opacity) {
  const size_t n = std::min(s.x.size(), s.y.size());
  std::ostringstream d;
  bool pen_down = false;
  double last_right = 0.0;
  for (size_t i = 0; i < n; ++i) {
    if (!Plottable(s.x[i], f.x_scale) || !Plottable(s.y[i], f.y_scale)) {
      pen_down = false;
      continue;
    }
    if (s.kind == Series::Kind::kLine) {
      d << (pen_down ? "L" : "M") << Num(f.X(s.x[i])) << " " << Num(f.Y(s.y[i]));
    } else {
      const double a = s.x[i] / s.band_ratio, b = s.x[i] * s.band_ratio;
      // Adjacent bands share an edge: join them with a vertical riser.
      const bool joined = pen_down && std::fabs(a / last_right - 1.0) < 1e-3;
      if (joined) {
        d << "V" << Num(f.Y(s.y[i]));
      } else {
        d << "M" << Num(f.X(a)) << " " << Num(f.Y(s.y[i]));
      }
      d << "H" << Num(f.X(b));
      last_right = b;
    }
    pen_down = true;
  }
  out << "<path d=\"" << d.str() << "\" fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\""
      << Num(s.line_width) << "\" stroke-linejoin=\"round\"";
  if (!s.dash.empty()) out << " stroke-dasharray=\"" << s.dash << "\"";
  out << opacity << "/>";
}

void DrawMarkers(std::ostream& out, const Frame& f, const Series& s, const std::string& opacity) {
  const size_t n = std::min(s.x.size(), s.y.size());
  const Marker marker = s.marker == Marker::kNone ? Marker::kCircle : s.marker;
  // A large cloud without tooltips is one path of every marker: the same
  // picture (strokes over every fill where markers overlap), and one element
  // for the browser to lay out instead of thousands (docs/reports.md).
  const bool merged = MergedMarkers(s);
  out << "<g" << opacity << ">";
  std::ostringstream path;
  // A marker on the pixel of one already drawn for this series adds nothing
  // to the picture, only bytes (tens of thousands of evaluations per figure).
  std::set<std::pair<long, long>> drawn;
  for (size_t i = 0; i < n; ++i) {
    if (!Plottable(s.x[i], f.x_scale) || !Plottable(s.y[i], f.y_scale)) continue;
    const double mx = f.X(s.x[i]), my = f.Y(s.y[i]);
    if (s.kind == Series::Kind::kScatter &&
        !drawn.emplace(std::lround(mx), std::lround(my)).second) {
      continue;
    }
    if (merged) {
      path << MarkerPath(marker, mx, my, s.marker_size);
      continue;
    }
    out << MarkerSvg(marker, mx, my, s.marker_size, s.color, s.filled, 1.0);
    if (i < s.tooltips.size() && !s.tooltips[i].empty()) {
      out << "><title>" << EscapeXml(s.tooltips[i]) << "</title></"
          << (marker == Marker::kCircle ? "circle" : (marker == Marker::kSquare ? "rect" : "path"))
          << ">";
    } else {
      out << "/>";
    }
  }
  if (merged) {
    const bool lines = marker == Marker::kCross;
    out << "<path d=\"" << path.str() << "\" fill=\""
        << (lines ? "none" : (s.filled ? s.color : "#ffffff")) << "\" stroke=\"" << s.color
        << "\" stroke-width=\"" << (lines ? "1.6" : "1.2") << "\"/>";
  }
  out << "</g>";
}

}  // namespace

void DrawSeries(std::ostream& out, const Frame& f, const Series& s) {
  if (s.kind == Series::Kind::kRugTop) {
    DrawRug(out, f, s);
    return;
  }
  const std::string opacity = s.opacity < 1.0 ? " opacity=\"" + Num(s.opacity) + "\"" : "";
  if (s.kind == Series::Kind::kLine || s.kind == Series::Kind::kStep) DrawPath(out, f, s, opacity);
  if (s.kind == Series::Kind::kScatter || s.marker != Marker::kNone) {
    DrawMarkers(out, f, s, opacity);
  }
}

namespace {

// Text on top of the data keeps a white halo.
const char* const kHalo =
    " paint-order=\"stroke\" stroke=\"#ffffff\" stroke-width=\"3\" stroke-linejoin=\"round\"";

struct Box {
  double x0, y0, x1, y1;
};

// Where an annotation's label goes: the first free slot of a few candidates
// around its point (right/left, then rows further up and down), boxes
// estimated from the text width, so that labels of nearby points do not
// overprint each other.
struct Slot {
  double x = 0.0, y = 0.0;
  bool to_left = false;
};
Slot PlaceLabel(const Frame& f, double px, double py, const std::string& text,
                std::vector<Box>* placed) {
  auto overlaps = [placed](const Box& b) {
    for (const auto& p : *placed) {
      if (b.x0 < p.x1 && p.x0 < b.x1 && b.y0 < p.y1 && p.y0 < b.y1) return true;
    }
    return false;
  };
  const double text_w = TextWidth(text, 11.0) * 1.08;  // bold
  const bool prefer_left = px > f.left + 0.65 * f.pw;
  for (int row : {-1, 1, -2, 2, -3, 3, -4, 4}) {
    for (bool side : {prefer_left, !prefer_left}) {
      const double cx = px + (side ? -10.0 : 10.0);
      const double cy = py + (row < 0 ? -6.0 + 14.0 * (row + 1) : 14.0 * row);
      const Box box{side ? cx - text_w : cx, cy - 10.0, side ? cx : cx + text_w, cy + 3.0};
      const bool inside =
          box.x0 >= f.left && box.x1 <= f.left + f.pw && box.y0 >= f.top && box.y1 <= f.top + f.ph;
      if (!inside || overlaps(box)) continue;
      placed->push_back(box);
      return {cx, cy, side};
    }
  }
  // Crowded: the default slot.
  return {px + (prefer_left ? -10.0 : 10.0), py - 6.0, prefer_left};
}

}  // namespace

void DrawReferenceLabels(std::ostream& out, const Frame& f,
                         const std::vector<ReferenceLine>& references) {
  for (const auto& r : references) {
    if (r.label.empty() || !Plottable(r.value, r.vertical ? f.x_scale : f.y_scale)) continue;
    if (r.vertical) {
      out << "<text x=\"" << Num(f.X(r.value) - 4) << "\" y=\"" << Num(f.top + 4)
          << "\" font-size=\"10.5\" fill=\"" << r.color << "\" text-anchor=\"end\""
          << " transform=\"rotate(-90 " << Num(f.X(r.value) - 4) << " " << Num(f.top + 4) << ")\""
          << kHalo << ">" << EscapeXml(r.label) << "</text>";
    } else {
      out << "<text x=\"" << Num(f.left + f.pw - 4) << "\" y=\"" << Num(f.Y(r.value) - 4)
          << "\" font-size=\"10.5\" fill=\"" << r.color << "\" text-anchor=\"end\"" << kHalo << ">"
          << EscapeXml(r.label) << "</text>";
    }
  }
}

void DrawAnnotations(std::ostream& out, const Frame& f,
                     const std::vector<Annotation>& annotations) {
  std::vector<Box> placed;
  for (const auto& a : annotations) {
    if (!Plottable(a.x, f.x_scale) || !Plottable(a.y, f.y_scale)) continue;
    const double px = f.X(a.x), py = f.Y(a.y);
    if (px < f.left || px > f.left + f.pw || py < f.top || py > f.top + f.ph) continue;
    const Slot slot = PlaceLabel(f, px, py, a.text, &placed);
    out << "<line x1=\"" << Num(px) << "\" y1=\"" << Num(py) << "\" x2=\"" << Num(slot.x)
        << "\" y2=\"" << Num(slot.y - 4.0) << "\" stroke=\"" << a.color
        << "\" stroke-width=\"0.8\"/>";
    out << "<text x=\"" << Num(slot.x) << "\" y=\"" << Num(slot.y)
        << "\" font-size=\"11\" font-weight=\"bold\""
        << " fill=\"" << a.color << "\" text-anchor=\"" << (slot.to_left ? "end" : "start") << "\""
        << kHalo << ">" << EscapeXml(a.text) << "</text>";
  }
}

}  // namespace railopt::runner::svg::detail
