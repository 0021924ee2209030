# The numerical-robustness sweep of the models over their schema ranges
# (docs/robustness.md): slow, so labelled "slow" with its own timeout.
if(TARGET railopt_pneumatic AND TARGET railopt_vehicle)
  add_executable(robustness_sweep_test model_sweep_test.cc design_sampler.cc sweep_runner.cc)
  target_link_libraries(robustness_sweep_test PRIVATE railopt_runner GTest::gtest_main
                        Threads::Threads railopt_options)
  target_compile_definitions(robustness_sweep_test PRIVATE RAILOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(robustness_sweep_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "slow" TIMEOUT 300 DISCOVERY_TIMEOUT 60)
endif()
