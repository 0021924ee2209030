# Optimizer layer: problems over models, design spaces, batch evaluation
# (OpenMP), NLopt and Ipopt drivers, multi-fidelity correction surfaces (dlib).
# Depends on src/ only.
find_package(NLopt REQUIRED)
find_package(dlib REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
railopt_upper_library(railopt_optim
  SOURCES problem.cc design_space.cc goals.cc model_problem.cc scenarios.cc scenario_problem.cc
          distributions.cc sensitivity.cc
          batch_evaluator.cc run_context.cc
          optimizer.cc ipopt_run.cc pareto.cc nsga2.cc epsilon_constraint.cc
          correction_surface.cc corrected_problem.cc
  DEPS railopt_model OpenMP::OpenMP_CXX NLopt::nlopt PkgConfig::IPOPT dlib::dlib)
# dlib's headers are large and define their own macros: compiled in a
# translation unit of their own, outside the unity batches.
set_source_files_properties(correction_surface.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

