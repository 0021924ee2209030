railopt_kind(reproduce SOURCES reproduce_kind.cc reproduce_section.cc reproduce_result.cc
  figure_tally.cc reproduction_markdown.cc DEPS railopt_design)
