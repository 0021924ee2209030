# Optimizer layer: problems over models, design spaces, batch evaluation
# (OpenMP), NLopt and Ipopt drivers. Depends on src/ only.
find_package(NLopt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
railopt_upper_library(railopt_optim
  SOURCES problem.cc design_space.cc model_problem.cc batch_evaluator.cc run_context.cc
          optimizer.cc ipopt_run.cc pareto.cc nsga2.cc epsilon_constraint.cc
  DEPS railopt_model OpenMP::OpenMP_CXX NLopt::nlopt PkgConfig::IPOPT)

# Parameter identification from measured PSDs: Ceres over the vehicle
# model's output spectra. A separate library so that railopt_optim does not
# depend on Ceres or on a particular model.
if(TARGET railopt_vehicle AND TARGET railopt_signal)
  find_package(Ceres REQUIRED)
  railopt_upper_library(railopt_identify
    SOURCES identify.cc
    DEPS railopt_optim railopt_vehicle railopt_signal Ceres::ceres Boost::headers)
endif()
