# Optimizers, problems, batch evaluation and the multi-objective search (Pareto
# machinery, NSGA-II, epsilon-constraint).
railopt_test(railopt_optim_test
  SOURCES optimizer_test.cc model_problem_test.cc design_space_test.cc stop_test.cc
          pareto_test.cc nsga2_test.cc epsilon_constraint_test.cc correction_surface_test.cc
          scenarios_test.cc sensitivity_test.cc
  DEPS railopt_optim railopt_analytic)
