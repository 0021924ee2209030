# Optimizer layer: problems over models, design spaces, batch evaluation
# (OpenMP), NLopt and Ipopt drivers. Depends on src/ only.
find_package(NLopt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
railopt_upper_library(railopt_optim
  SOURCES problem.cc design_space.cc goals.cc model_problem.cc scenarios.cc scenario_problem.cc
          distributions.cc sensitivity.cc
          batch_evaluator.cc run_context.cc
          optimizer.cc ipopt_run.cc pareto.cc nsga2.cc epsilon_constraint.cc
  DEPS railopt_model OpenMP::OpenMP_CXX NLopt::nlopt PkgConfig::IPOPT)

