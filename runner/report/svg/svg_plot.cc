#include <railopt/runner/report/svg/svg_plot.h>

#include <sstream>

#include "svg_parts.h"

namespace railopt::runner::svg {

void Plot::Add(Series series) {
  if (series.color.empty()) series.color = PaletteColor(series_.size());
  series_.push_back(std::move(series));
}

std::string Plot::Svg() const {
  using namespace detail;
  const PlotOptions& o = options_;
  const std::string id = o.id.empty() ? "plot" : o.id;
  const Extents extents = DataExtents(series_, references_, o);
  const Axes axes = ChooseAxes(extents, o);
  Legend legend;
  const Frame frame = LayoutFrame(o, axes, series_, &legend);

  std::ostringstream out;
  DrawHeader(out, o, frame, id);
  DrawGrid(out, frame, axes);
  // Data, clipped to the plot area.
  out << "<g clip-path=\"url(#clip-" << id << ")\">";
  DrawReferences(out, frame, references_);
  for (const auto& s : series_) DrawSeries(out, frame, s);
  out << "</g>";
  // Reference-line labels and annotations, on top of the data.
  DrawReferenceLabels(out, frame, references_);
  DrawAnnotations(out, frame, annotations_);
  if (!extents.has_data) {
    out << "<text x=\"" << Num(frame.left + frame.pw / 2) << "\" y=\""
        << Num(frame.top + frame.ph / 2)
        << "\" font-size=\"13\" fill=\"#888\" text-anchor=\"middle\">no data</text>";
  }
  DrawFrameAndTicks(out, frame, axes);
  DrawAxisLabels(out, o, frame, axes);
  DrawLegend(out, frame, legend);
  out << "</svg>";
  return out.str();
}

}  // namespace railopt::runner::svg
