# Identification from measured PSDs (identify/): fits, synthetic ride tests of
# the vehicle and the coverage of the reported intervals (20 trials in the unit
# test).
if(TARGET railopt_identify)
  railopt_test(railopt_identify_test SOURCES identify_test.cc DEPS railopt_identify railopt_vehicle)
  # The 1000-trial coverage check (about 2.5 min on one core): label "coverage";
  # scripts/test.sh (and CI) runs it, `ctest -LE coverage` skips it.
  railopt_test(railopt_identify_slow_test SOURCES identify_test.cc
               DEPS railopt_identify railopt_vehicle LABELS coverage)
  target_compile_definitions(railopt_identify_slow_test PRIVATE RAILOPT_IDENTIFY_SLOW_TESTS=1)
endif()
