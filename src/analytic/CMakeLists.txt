railopt_core_library(railopt_analytic
  SOURCES oscillator_model.cc
  DEPS railopt_model)
# The analytic models in the model registry, by name.
railopt_registrations(railopt_analytic_models
  SOURCES analytic_registration.cc DEPS railopt_analytic)
