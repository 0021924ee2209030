// The figure around the data: the <svg> element's head, the grid, the frame
// with its ticks and tick labels, the axis labels and the note (svg_parts.h).
#include <string>
#include <vector>

#include "svg_parts.h"

namespace railopt::runner::svg::detail {

void DrawHeader(std::ostream& out, const PlotOptions& o, const Frame& f, const std::string& id) {
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"" << Num(o.width)
      << "\" height=\"" << Num(o.height) << "\" viewBox=\"0 0 " << Num(o.width) << " "
      << Num(o.height)
      << "\" font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\" role=\"img\">";
  if (!o.title.empty()) out << "<title>" << EscapeXml(o.title) << "</title>";
  out << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>";
  out << "<defs><clipPath id=\"clip-" << id << "\"><rect x=\"" << Num(f.left) << "\" y=\""
      << Num(f.top) << "\" width=\"" << Num(f.pw) << "\" height=\"" << Num(f.ph)
      << "\"/></clipPath></defs>";
  if (!o.title.empty()) {
    out << "<text x=\"" << Num(f.left) << "\" y=\"" << Num(8.0 + kTitleFontPx) << "\" font-size=\""
        << Num(kTitleFontPx) << "\" font-weight=\"bold\" fill=\"#222\">" << EscapeXml(o.title)
        << "</text>";
  }
}

void DrawGrid(std::ostream& out, const Frame& f, const Axes& axes) {
  // Minor lines lighter than major ones.
  out << "<g stroke-width=\"1\">";
  auto grid_x = [&](double v, const char* colour) {
    const double px = f.X(v);
    if (px < f.left - 0.5 || px > f.left + f.pw + 0.5) return;
    out << "<line x1=\"" << Num(px) << "\" y1=\"" << Num(f.top) << "\" x2=\"" << Num(px)
        << "\" y2=\"" << Num(f.top + f.ph) << "\" stroke=\"" << colour << "\"/>";
  };
  auto grid_y = [&](double v, const char* colour) {
    const double py = f.Y(v);
    if (py < f.top - 0.5 || py > f.top + f.ph + 0.5) return;
    out << "<line x1=\"" << Num(f.left) << "\" y1=\"" << Num(py) << "\" x2=\"" << Num(f.left + f.pw)
        << "\" y2=\"" << Num(py) << "\" stroke=\"" << colour << "\"/>";
  };
  for (double v : axes.xt.minor) grid_x(v, "#f1f1f1");
  for (double v : axes.yt.minor) grid_y(v, "#f1f1f1");
  for (double v : axes.xt.major) grid_x(v, "#dcdcdc");
  for (double v : axes.yt.major) grid_y(v, "#dcdcdc");
  out << "</g>";
}

void DrawFrameAndTicks(std::ostream& out, const Frame& f, const Axes& axes) {
  const double left = f.left, top = f.top, pw = f.pw, ph = f.ph;
  out << "<rect x=\"" << Num(left) << "\" y=\"" << Num(top) << "\" width=\"" << Num(pw)
      << "\" height=\"" << Num(ph) << "\" fill=\"none\" stroke=\"#333\" stroke-width=\"1\"/>";
  out << "<g font-size=\"" << Num(kTickFontPx) << "\" fill=\"#333\">";
  const Ticks& xt = axes.xt;
  const Ticks& yt = axes.yt;
  for (size_t i = 0; i < xt.major.size(); ++i) {
    const double px = f.X(xt.major[i]);
    if (px < left - 0.5 || px > left + pw + 0.5) continue;
    out << "<line x1=\"" << Num(px) << "\" y1=\"" << Num(top + ph) << "\" x2=\"" << Num(px)
        << "\" y2=\"" << Num(top + ph + 5) << "\" stroke=\"#333\"/>";
    out << "<text x=\"" << Num(px) << "\" y=\"" << Num(top + ph + 7 + kTickFontPx)
        << "\" text-anchor=\"middle\">" << EscapeXml(xt.labels[i]) << "</text>";
  }
  for (size_t i = 0; i < yt.major.size(); ++i) {
    const double py = f.Y(yt.major[i]);
    if (py < top - 0.5 || py > top + ph + 0.5) continue;
    out << "<line x1=\"" << Num(left - 5) << "\" y1=\"" << Num(py) << "\" x2=\"" << Num(left)
        << "\" y2=\"" << Num(py) << "\" stroke=\"#333\"/>";
    out << "<text x=\"" << Num(left - 7) << "\" y=\"" << Num(py + 0.36 * kTickFontPx)
        << "\" text-anchor=\"end\">" << EscapeXml(yt.labels[i]) << "</text>";
  }
  for (double v : (f.x_scale == Scale::kLog ? xt.minor : std::vector<double>{})) {
    const double px = f.X(v);
    out << "<line x1=\"" << Num(px) << "\" y1=\"" << Num(top + ph) << "\" x2=\"" << Num(px)
        << "\" y2=\"" << Num(top + ph + 3) << "\" stroke=\"#333\"/>";
  }
  for (double v : (f.y_scale == Scale::kLog ? yt.minor : std::vector<double>{})) {
    const double py = f.Y(v);
    out << "<line x1=\"" << Num(left - 3) << "\" y1=\"" << Num(py) << "\" x2=\"" << Num(left)
        << "\" y2=\"" << Num(py) << "\" stroke=\"#333\"/>";
  }
  out << "</g>";
}

void DrawAxisLabels(std::ostream& out, const PlotOptions& o, const Frame& f, const Axes& axes) {
  // With the power of ten of mantissa ticks.
  std::string x_label = o.x_label, y_label = o.y_label;
  if (axes.xt.exponent != 0) x_label += "  ×10" + Superscript(axes.xt.exponent);
  if (axes.yt.exponent != 0) y_label += "  ×10" + Superscript(axes.yt.exponent);
  out << "<text x=\"" << Num(f.left + f.pw / 2) << "\" y=\""
      << Num(f.top + f.ph + 7 + kTickFontPx + 8 + kLabelFontPx) << "\" font-size=\""
      << Num(kLabelFontPx) << "\" text-anchor=\"middle\" fill=\"#222\">" << EscapeXml(x_label)
      << "</text>";
  const double ylx = 10.0 + kLabelFontPx, yly = f.top + f.ph / 2;
  out << "<text x=\"" << Num(ylx) << "\" y=\"" << Num(yly) << "\" font-size=\"" << Num(kLabelFontPx)
      << "\" text-anchor=\"middle\" fill=\"#222\" transform=\"rotate(-90 " << Num(ylx) << " "
      << Num(yly) << ")\">" << EscapeXml(y_label) << "</text>";
  if (!o.note.empty()) {
    out << "<text x=\"" << Num(f.left + f.pw / 2) << "\" y=\"" << Num(o.height - 6)
        << "\" font-size=\"10.5\" text-anchor=\"middle\" fill=\"#666\">" << EscapeXml(o.note)
        << "</text>";
  }
}

}  // namespace railopt::runner::svg::detail
