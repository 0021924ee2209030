# The numerical-robustness sweep of the models over their schema ranges
# (docs/robustness.md): slow, so labelled "slow" with its own timeout.
if(TARGET railopt_pneumatic AND TARGET railopt_vehicle)
  railopt_test(railopt_robustness_test
    SOURCES model_sweep_test.cc design_sampler.cc sweep_runner.cc
    DEPS railopt_runner Threads::Threads LABELS slow PROPERTIES TIMEOUT 300 PROCESSORS 2)  # 2 sweep threads
endif()
