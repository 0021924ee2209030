# The runner's tests: study files, kinds, recorder, cluster, CLI, reports; the
# section 3.4c gain search (GainSearch) carries the label "reproduction". The
# tests of a kind whose library is not in the build (identify) are left out,
# and so are those of models absent from it: a TSan build without the vehicle
# and pneumatic physics runs the recorder and study tests over the analytic
# oscillator.
set(sources study_file_test.cc cli_test.cc cluster_test.cc cases_csv_test.cc case_listing_test.cc
            progress_front_test.cc design_study_test.cc recorder_test.cc run_test.cc
            scenario_study_test.cc sensitivity_study_test.cc
            ride_test_study_test.cc profile_study_test.cc verify_study_test.cc report_test.cc
            recorder_migration_test.cc report_scale_test.cc
            verify_front_test.cc verify_refine_test.cc verify_rules_test.cc)
if(TARGET railopt_vehicle)
  list(APPEND sources step_check_test.cc gain_search_test.cc verify_vehicle_test.cc
       study_problem_test.cc absent_goals_test.cc)
  # pagmo2 (Debian libpagmo-dev) is a test-time peer: its NSGA-II on a study
  # as a problem (include/railopt/runner/design/study_problem.h). Without it that test is left out.
  find_package(pagmo CONFIG QUIET)
  if(pagmo_FOUND)
    list(APPEND sources study_problem_pagmo_test.cc)
  endif()
endif()
if(TARGET railopt_identify)
  # The `identify` study kind: contract, section 2.4 study, data errors.
  list(APPEND sources identify_study_test.cc ride_test_example_test.cc)
endif()
railopt_test(railopt_runner_test SOURCES ${sources} DEPS railopt_runner
             FILTER "GainSearch.*" FILTER_LABELS reproduction)
target_compile_definitions(railopt_runner_test PRIVATE RAILOPT_BINARY="$<TARGET_FILE:railopt>")
if(pagmo_FOUND)
  target_link_libraries(railopt_runner_test PRIVATE Pagmo::pagmo)
endif()
add_dependencies(railopt_runner_test railopt)
