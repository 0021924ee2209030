railopt_kind(evaluate SOURCES evaluate_kind.cc evaluate_section.cc)
