railopt_kind(sweep SOURCES sweep_kind.cc sweep_section.cc DEPS railopt_design)
