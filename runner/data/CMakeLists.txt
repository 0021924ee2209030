# The data kinds' common parts (ride-test, profile, identify): data entries and
# Welch sections of a study file.
railopt_upper_library(railopt_data
  SOURCES data_entries.cc welch_section.cc
  DEPS railopt_study railopt_signal)
