railopt_core_library(railopt_model
  SOURCES parameter.cc model.cc model_registry.cc
  DEPS railopt_core)
