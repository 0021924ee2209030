# Study runner: reads study files (TOML), resolves parameters, drives the models
# (and, for optimizer studies, optim/; for identify studies, identify/), writes
# results. Its rooms are libraries of their own, each a tier of
# tests/layering_test.sh (docs/architecture.md):
#   base (0)  report/svg, cluster (1)  record (2)  study (3)  design, data (4)
#   report (5)  kinds/<kind> (6)  serve (7)
# railopt::runner is all of them with every study kind and model registered.
add_subdirectory(base)
add_subdirectory(report/svg)
add_subdirectory(cluster)
add_subdirectory(record)
add_subdirectory(study)
add_subdirectory(design)
add_subdirectory(data)
add_subdirectory(report)
add_subdirectory(kinds)

add_library(railopt_runner INTERFACE)
target_link_libraries(railopt_runner INTERFACE railopt_kinds railopt_report railopt_design
  railopt_data railopt_study railopt_record railopt_cluster railopt_runner_base)
# Every model library of this build, registered by name.
foreach(models railopt_analytic_models railopt_pneumatic_models railopt_vehicle_models)
  if(TARGET ${models})
    target_link_libraries(railopt_runner INTERFACE ${models})
  endif()
endforeach()
railopt_export(railopt_runner)

# The dashboard (`railopt serve`): its own library above the runner, built when
# cpp-httplib is found.
add_subdirectory(serve)
