railopt_test(railopt_runner_test SOURCES study_file_test.cc step_check_test.cc cli_test.cc cluster_test.cc cases_csv_test.cc progress_front_test.cc design_study_test.cc recorder_test.cc
             run_test.cc ride_test_study_test.cc profile_study_test.cc verify_study_test.cc
             DEPS railopt_runner)
target_compile_definitions(railopt_runner_test PRIVATE RAILOPT_BINARY="$<TARGET_FILE:railopt>")
add_dependencies(railopt_runner_test railopt)
railopt_test(railopt_gain_search_test SOURCES gain_search_test.cc DEPS railopt_runner
             LABELS reproduction)

# The `identify` study kind: contract, section 2.4 study, data errors.
if(TARGET railopt_identify)
  railopt_test(railopt_identify_study_test SOURCES identify_study_test.cc ride_test_example_test.cc
               DEPS railopt_runner)
endif()
# Study reports: SVG plotting and the HTML report of study folders.
railopt_test(railopt_report_test SOURCES report_test.cc DEPS railopt_runner)
