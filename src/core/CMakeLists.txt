railopt_core_library(railopt_core
  SOURCES deadline.cc error.cc format.cc units.cc
  DEPS)
