# Design studies (optimize, sweep, pareto, sensitivity): the design space of a
# study, its problem, scenarios, verification on a second model, refinement.
railopt_upper_library(railopt_design
  SOURCES design_study.cc design_evaluator.cc study_problem.cc study_scenarios.cc
          verify_study.cc verify_parse.cc verify_rules.cc refinement.cc step_check.cc
          verification.cc verification_text.cc computed_metrics.cc
  DEPS railopt_study railopt_record railopt_optim OpenMP::OpenMP_CXX)
