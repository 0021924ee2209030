railopt_domain_tests(pneumatic
  orifice_flow_test.cc chamber_test.cc valve_test.cc sizing_test.cc single_mass_test.cc
  airmass_model_test.cc valve_bandwidth_test.cc linearization_test.cc)
railopt_domain_tests(pneumatic reproduction_test.cc LABELS reproduction)
