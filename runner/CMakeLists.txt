# Study runner: reads study files (TOML), resolves parameters, drives the models
# (and, for optimizer studies, optim/), writes results. Depends on src/ and optim/.
railopt_upper_library(railopt_runner
  SOURCES toml_util.cc study_file.cc model_registry.cc run.cc output.cc design_study.cc
          recorder.cc recording_problem.cc pareto_study.cc
          report.cc svg_plot.cc  # study reports
  DEPS railopt_model railopt_analytic railopt_optim tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
       OpenMP::OpenMP_CXX SQLite::SQLite3 Threads::Threads)
foreach(model_library railopt_pneumatic railopt_vehicle)
  if(TARGET ${model_library})
    target_link_libraries(railopt_runner PUBLIC ${model_library})
    string(TOUPPER ${model_library} flag)
    target_compile_definitions(railopt_runner PRIVATE HAVE_${flag}=1)
  endif()
endforeach()

# Study kind "identify": Ceres fits of the vehicle's output PSDs.
if(TARGET railopt_identify)
  target_sources(railopt_runner PRIVATE identify_study.cc)
  target_link_libraries(railopt_runner PUBLIC railopt_identify)
  target_compile_definitions(railopt_runner PRIVATE HAVE_RAILOPT_IDENTIFY=1)
endif()

# The code version recorded with every study.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty
                OUTPUT_VARIABLE RAILOPT_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT RAILOPT_GIT_REVISION)
  set(RAILOPT_GIT_REVISION "unknown")
endif()
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/runner/version.h @ONLY)
target_include_directories(railopt_runner PRIVATE ${PROJECT_BINARY_DIR}/generated)
