# SVG plots of the report: axes, ticks, series, legends.
railopt_upper_library(railopt_report_svg
  SOURCES svg_plot.cc svg_ticks.cc svg_layout.cc svg_axes.cc svg_series.cc svg_legend.cc
  DEPS railopt_core)
