# Identification from measured PSDs (identify/): fits, synthetic ride tests of
# the vehicle and the coverage of the reported intervals (20 trials in the unit
# test). The 1000-trial coverage check (SlowCoverageOfIntervals, about 2 min on
# one core) carries the label "coverage": scripts/test.sh (and CI) runs it,
# `ctest -LE coverage` skips it.
if(TARGET railopt_identify)
  railopt_test(railopt_identify_test SOURCES identify_test.cc DEPS railopt_identify railopt_vehicle
               FILTER "IdentifyTest.Slow*" FILTER_LABELS coverage
               FILTER_PROPERTIES COST 120)
endif()
