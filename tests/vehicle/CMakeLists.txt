railopt_domain_tests(vehicle
  lateral_model_test.cc active_control_test.cc frequency_response_test.cc vehicle_model_test.cc
  modal_response_test.cc real_eigenvalues_test.cc eigen_analysis_test.cc vehicle_gradient_test.cc
  pneumatic_car_test.cc vehicle_time_test.cc)
railopt_domain_tests(vehicle vehicle_reproduction_test.cc LABELS reproduction)
if(TARGET railopt_analytic)
  railopt_test(vehicle_spectra_adapter_test SOURCES vehicle_spectra_adapter_test.cc
               DEPS railopt_vehicle railopt_analytic LABELS unit)
endif()
