railopt_kind(optimize SOURCES optimize_kind.cc optimize_section.cc DEPS railopt_design)
