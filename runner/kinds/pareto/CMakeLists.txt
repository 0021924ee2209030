railopt_kind(pareto SOURCES pareto_kind.cc pareto_section.cc DEPS railopt_design)
