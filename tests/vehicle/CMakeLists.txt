# The thesis tables of chapters 2-3 (VehicleReproductionTest) carry the label
# "reproduction".
set(sources
  lateral_model_test.cc active_control_test.cc frequency_response_test.cc vehicle_model_test.cc
  modal_response_test.cc real_eigenvalues_test.cc eigen_analysis_test.cc vehicle_gradient_test.cc
  pneumatic_car_test.cc vehicle_time_test.cc vehicle_reproduction_test.cc sensor_chain_test.cc
  design_limits_test.cc sensor_noise_test.cc absent_metrics_test.cc critical_speed_continuation_test.cc)
set(deps railopt_vehicle)
if(TARGET railopt_analytic)
  list(APPEND sources vehicle_spectra_adapter_test.cc)
  list(APPEND deps railopt_analytic)
endif()
railopt_test(railopt_vehicle_test SOURCES ${sources} DEPS ${deps}
             FILTER "VehicleReproductionTest.*" FILTER_LABELS reproduction)
