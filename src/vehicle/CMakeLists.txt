railopt_core_library(railopt_vehicle
  SOURCES lateral_model.cc active_control.cc eigen_analysis.cc real_eigenvalues.cc
    frequency_response.cc modal_response.cc response_sweep.cc sensor_chain.cc
    pneumatic_car.cc design_limits.cc vehicle_model.cc vehicle_spectra_adapter.cc
    track_excitation.cc time_domain_car.cc vehicle_time_model.cc sampled_controller.cc
    ensemble_contact_rate.cc metric_requirements.cc modal_response_build.cc vehicle_schema.cc
    vehicle_parameters.cc vehicle_validation.cc vehicle_metrics.cc vehicle_gradients.cc
    modes_model.cc critical_speed_continuation.cc
  DEPS railopt_pneumatic railopt_signal railopt_ode railopt_track railopt_ride railopt_model railopt_core Eigen3::Eigen OpenMP::OpenMP_CXX)
# The vehicle models in the model registry, by name.
railopt_registrations(railopt_vehicle_models
  SOURCES vehicle_registration.cc DEPS railopt_vehicle)
