railopt_kind(sensitivity SOURCES sensitivity_kind.cc sensitivity_section.cc sensitivity_study.cc
  DEPS railopt_design)
