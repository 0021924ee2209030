# The runner's base: values as JSON writes them, and the code version.
railopt_upper_library(railopt_runner_base
  SOURCES json_values.cc json_value.cc version.cc
  DEPS railopt_model nlohmann_json::nlohmann_json)
# The code version recorded with every study and printed by --version: the
# git revision is read at every build (cmake/GitRevision.cmake rewrites the
# header only when the revision changed), so a rebuild after a commit reports
# the new revision without reconfiguring. Only version.cc includes it.
set(version_header ${CMAKE_CURRENT_BINARY_DIR}/generated/version.h)
add_custom_target(railopt_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/version.h.in -DOUTPUT=${version_header}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake
  BYPRODUCTS ${version_header}
  COMMENT "Reading the git revision")
add_dependencies(railopt_runner_base railopt_git_revision)
target_include_directories(railopt_runner_base PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
