railopt_test(railopt_optim_test
  SOURCES optimizer_test.cc model_problem_test.cc design_space_test.cc stop_test.cc
  DEPS railopt_optim railopt_analytic)

# Multi-objective search: Pareto machinery, NSGA-II, epsilon-constraint.
railopt_test(railopt_pareto_test
  SOURCES pareto_test.cc nsga2_test.cc epsilon_constraint_test.cc
  DEPS railopt_optim)

# Identification from measured PSDs: fits, synthetic ride tests and the
# coverage of the reported intervals (20 trials in the unit test).
if(TARGET railopt_identify)
  railopt_test(railopt_identify_test SOURCES identify_test.cc DEPS railopt_identify)
  # The 1000-trial coverage check (about 2.5 min on one core): label "coverage";
  # scripts/test.sh (and CI) runs it, `ctest -LE coverage` skips it.
  railopt_test(railopt_identify_slow_test SOURCES identify_test.cc DEPS railopt_identify LABELS coverage)
  target_compile_definitions(railopt_identify_slow_test PRIVATE RAILOPT_IDENTIFY_SLOW_TESTS=1)
endif()
