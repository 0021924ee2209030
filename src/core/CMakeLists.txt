railopt_core_library(railopt_core
  SOURCES error.cc format.cc units.cc
  DEPS)
