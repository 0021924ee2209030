// The plot types the report's figure code names unqualified. Including this
// header also silences -Wmissing-field-initializers for the file: the figures
// build svg::Series with designated initializers that give only the fields
// differing from the defaults, and GCC 12 flags every omitted field although
// each has a default member initializer. Internal to runner/report/.
#pragma once

#include <railopt/runner/report/svg/svg_plot.h>

#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace railopt::runner::report {

using svg::Marker;
using svg::Plot;
using svg::PlotOptions;
using svg::Scale;
using svg::Series;

}  // namespace railopt::runner::report
