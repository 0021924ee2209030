# Tests live beside their subject by name: tests/pneumatic/orifice_flow_test.cc
# tests src/pneumatic/orifice_flow.*. Labels: "unit" (fast, default CI suite),
# "reproduction" (thesis tables), "slow", "coverage", "browser", "python",
# "mpi" (CONTRIBUTING.md lists their costs).
#
# A test that runs studies on 2 threads (or MPI ranks) declares PROCESSORS 2,
# so that `ctest -j2` on a 2-core host runs nothing beside it; COST starts the
# long tests first. ctest schedules by both.
railopt_add_domains(core model analytic ode pneumatic track ride vehicle signal
                    ALWAYS optim identify runner serve apps robustness)
add_test(NAME layering COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layering PROPERTIES LABELS "unit")
# The code's shape outside tests/ (scripts/code_metrics.py): no file over 600
# lines, no function over 80; and the script's self-test on known sources.
add_test(NAME code_shape COMMAND ${PROJECT_SOURCE_DIR}/scripts/code_metrics.py --check
         --max-file-lines 600 --max-function-lines 80 ${PROJECT_SOURCE_DIR})
add_test(NAME code_shape_self_test COMMAND ${PROJECT_SOURCE_DIR}/scripts/code_metrics.py --self-test)
set_tests_properties(code_shape code_shape_self_test PROPERTIES LABELS "unit")
if(TARGET railopt_pneumatic AND TARGET railopt_vehicle)
  add_test(NAME reproduction_reports
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reproduction_reports_test.sh $<TARGET_FILE:railopt> ${PROJECT_SOURCE_DIR})
  set_tests_properties(reproduction_reports PROPERTIES LABELS "reproduction" TIMEOUT 300)
endif()
if(TARGET railopt_pneumatic)
  add_test(NAME resume_after_sigkill
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/faults/resume_kill_test.sh $<TARGET_FILE:railopt> ${PROJECT_SOURCE_DIR})
  set_tests_properties(resume_after_sigkill PROPERTIES LABELS "slow" TIMEOUT 300 PROCESSORS 2)
  # Faults injected into studies: a full disk, a damaged database, inputs changed
  # before resume, hanging evaluations; and 20 SIGKILLs of one Pareto study.
  add_test(NAME faults_injected
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/faults/faults_test.sh $<TARGET_FILE:railopt> ${PROJECT_SOURCE_DIR})
  add_test(NAME kill_cycles
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/faults/kill_cycles_test.sh $<TARGET_FILE:railopt> ${PROJECT_SOURCE_DIR})
  set_tests_properties(faults_injected kill_cycles PROPERTIES LABELS "slow" TIMEOUT 600
                       PROCESSORS 2)
  # A refining Pareto study ([verify] refine) killed between its rounds resumes
  # to the uninterrupted refinement.
  add_test(NAME refine_after_sigkill
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/faults/refine_kill_test.sh $<TARGET_FILE:railopt> ${PROJECT_SOURCE_DIR})
  set_tests_properties(refine_after_sigkill PROPERTIES LABELS "slow" TIMEOUT 600 PROCESSORS 2)
  set_tests_properties(faults_injected PROPERTIES COST 30)
  set_tests_properties(kill_cycles PROPERTIES COST 100)
endif()
# The case database read by another SQLite program through railopt's loadable
# extension (railopt_value). Not in the sanitizer builds: an instrumented
# extension cannot be loaded by an uninstrumented Python.
if(TARGET railopt_vehicle AND NOT RAILOPT_SANITIZE AND NOT RAILOPT_FUZZ AND NOT RAILOPT_TSAN)
  add_test(NAME sqlite_extension
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sqlite_extension_test.sh $<TARGET_FILE:railopt>
                   $<TARGET_FILE:railopt_sqlite> ${PROJECT_SOURCE_DIR})
  set_tests_properties(sqlite_extension PROPERTIES LABELS "unit" TIMEOUT 120)
endif()
# The HTML report in a real browser: two small Pareto studies, `railopt report`,
# then Debian's headless Chromium loads each page (no errors, no network, a
# screenshot that shows the plots). Skipped (77) only without chromium.
if(TARGET railopt_pneumatic AND TARGET railopt_vehicle)
  add_test(NAME report_browser
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.sh $<TARGET_FILE:railopt> ${PROJECT_SOURCE_DIR})
  set_tests_properties(report_browser PROPERTIES LABELS "browser" TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
# The dashboard in a real browser: a running Pareto study served by `railopt
# serve`, its page loaded twice in headless Chromium while it runs (the count
# rises, the front appears). Skipped (77) without chromium or without serve.
if(TARGET railopt_serve AND TARGET railopt_vehicle)
  add_test(NAME serve_browser
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/serve_browser_test.sh $<TARGET_FILE:railopt> ${PROJECT_SOURCE_DIR})
  set_tests_properties(serve_browser PROPERTIES LABELS "browser" TIMEOUT 600 SKIP_RETURN_CODE 77
                       PROCESSORS 2)
endif()
# The Python package (python/, docs/python.md): pytest against the module of
# this build and its CLI, and the examples in examples/python/.
if(TARGET railopt_python)
  add_test(NAME python_package
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_package PROPERTIES LABELS "python" TIMEOUT 600 PROCESSORS 2
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;RAILOPT_CLI=$<TARGET_FILE:railopt>;RAILOPT_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=2")
endif()
# The install: cmake --install into a temporary prefix, the installed layout and
# pkg-config file, then examples/downstream built against it (find_package(railopt 0.2)).
if(TARGET railopt_vehicle AND TARGET railopt_identify)
  add_test(NAME install_downstream
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_downstream PROPERTIES LABELS "slow" TIMEOUT 900 PROCESSORS 2)
endif()
# Distributed studies under mpirun (3 ranks on loopback): the same results on
# any number of ranks, a killed worker or rank 0 completed by resume, one
# message for bad input (docs/distributed.md). Skipped (77) without mpirun.
if(TARGET railopt_mpi AND TARGET railopt_vehicle)
  add_test(NAME mpi_studies
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_test.sh $<TARGET_FILE:railopt> ${PROJECT_SOURCE_DIR})
  # Three ranks on a 2-core host: nothing else runs beside them.
  set_tests_properties(mpi_studies PROPERTIES LABELS "mpi" TIMEOUT 900 SKIP_RETURN_CODE 77
                       PROCESSORS 2 COST 70)
endif()
