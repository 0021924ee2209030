# Pneumatic actuator engine (thesis chapters 4-5, appendices C-E): components,
# simulations (VALVE.FOR, STROKE.FOR, AIRMASS.FOR) and the Model implementations.
railopt_core_library(railopt_pneumatic
  SOURCES orifice_flow.cc chamber.cc valve.cc single_mass.cc valve_actuator.cc sizing.cc
    linear_actuator.cc flow_statistics.cc linear_actuator_keys.cc truck_actuator.cc linear_single_mass.cc
    model_common.cc airmass_model.cc actuator_models.cc sizing_model.cc
  DEPS railopt_ode railopt_model railopt_core Eigen3::Eigen)
# The pneumatic models in the model registry, by name.
railopt_registrations(railopt_pneumatic_models
  SOURCES pneumatic_registration.cc DEPS railopt_pneumatic)
