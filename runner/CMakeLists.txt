# Study runner: reads study files (TOML), resolves parameters, drives the models
# (and, for optimizer studies, optim/; for identify studies, identify/), writes
# results. Depends on src/, optim/ and identify/.
railopt_upper_library(railopt_runner
  SOURCES toml_util.cc study_file.cc model_registry.cc run.cc output.cc figure_tally.cc reproduction_markdown.cc step_check.cc design_study.cc
          study_overrides.cc study_search.cc version.cc json_values.cc listings.cc design_evaluator.cc study_problem.cc study_command.cc cluster.cc cluster_dispatch.cc distributed.cc recorder.cc recorder_sqlite.cc folder_lock.cc input_files.cc case_reader.cc recording_problem.cc study_kind.cc
          study_scenarios.cc sensitivity_study.cc kinds/sensitivity_kind.cc
          verification.cc verification_text.cc verify_study.cc verify_parse.cc verify_rules.cc
          refinement.cc
          kinds/evaluate_kind.cc kinds/reproduce_kind.cc kinds/optimize_kind.cc
          kinds/sweep_kind.cc kinds/pareto_kind.cc kinds/ride_test_kind.cc kinds/profile_kind.cc
          data_entries.cc welch_section.cc ride_test_study.cc ride_test_case.cc profile_study.cc
          # study reports: runner/report/report.h
          report/report.cc report/study_folder.cc report/study_outline.cc report/selection.cc
          report/reevaluation.cc report/text.cc report/page.cc report/style.cc report/figures.cc
          report/design_table.cc report/chosen_section.cc report/kind_report.cc
          report/evaluate_section.cc report/reproduce_section.cc report/optimize_section.cc
          report/sweep_section.cc report/pareto_section.cc report/ride_test_section.cc
          report/profile_section.cc report/verification_section.cc report/sensitivity_section.cc
          report/svg_plot.cc report/svg_ticks.cc report/svg_layout.cc report/svg_axes.cc
          report/svg_series.cc report/svg_legend.cc
  DEPS railopt_model railopt_analytic railopt_signal railopt_optim tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
       OpenMP::OpenMP_CXX SQLite::SQLite3 Threads::Threads ${CMAKE_DL_LIBS})
# Bare study names ("railopt run vehicle") are looked up in the installed
# share/railopt/studies too (runner/study_search.h).
target_compile_definitions(railopt_runner PRIVATE
  RAILOPT_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/railopt")
foreach(model_library railopt_pneumatic railopt_vehicle)
  if(TARGET ${model_library})
    target_link_libraries(railopt_runner PUBLIC ${model_library})
    string(TOUPPER ${model_library} flag)
    target_compile_definitions(railopt_runner PRIVATE HAVE_${flag}=1)
  endif()
endforeach()

# Study kind "identify": Ceres fits of a model's output PSDs (identify/).
if(TARGET railopt_identify)
  target_sources(railopt_runner PRIVATE identify_study.cc identify_study_data.cc
    identify_multistart.cc kinds/identify_kind.cc)
  target_link_libraries(railopt_runner PUBLIC railopt_identify)
  target_compile_definitions(railopt_runner PRIVATE HAVE_RAILOPT_IDENTIFY=1)
endif()

# The code version recorded with every study and printed by --version: the
# git revision is read at every build (cmake/GitRevision.cmake rewrites the
# header only when the revision changed), so a rebuild after a commit reports
# the new revision without reconfiguring. Only version.cc includes it.
set(version_header ${PROJECT_BINARY_DIR}/generated/railopt/runner/version.h)
add_custom_target(railopt_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/version.h.in -DOUTPUT=${version_header}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake
  BYPRODUCTS ${version_header}
  COMMENT "Reading the git revision")
add_dependencies(railopt_runner railopt_git_revision)
target_include_directories(railopt_runner PRIVATE ${PROJECT_BINARY_DIR}/generated)

# The dashboard (`railopt serve`): its own library, built when cpp-httplib is found.
add_subdirectory(serve)
