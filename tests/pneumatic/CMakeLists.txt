# The thesis tables of chapter 4-5 (ReproductionTest) carry the label "reproduction".
railopt_test(railopt_pneumatic_test
  SOURCES orifice_flow_test.cc chamber_test.cc valve_test.cc sizing_test.cc single_mass_test.cc
          airmass_model_test.cc valve_bandwidth_test.cc linearization_test.cc reproduction_test.cc
          flow_statistics_test.cc absent_air_metrics_test.cc
  DEPS railopt_pneumatic railopt_pneumatic_models
  FILTER "ReproductionTest.*" FILTER_LABELS reproduction)
