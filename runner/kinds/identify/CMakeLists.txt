# Ceres fits of a model's output PSDs (identify/), built when identify/ is.
if(TARGET railopt_identify)
  railopt_kind(identify SOURCES identify_kind.cc identify_study.cc identify_study_data.cc identify_multistart.cc
    DEPS railopt_kind_ride_test railopt_design railopt_data railopt_identify)
endif()
