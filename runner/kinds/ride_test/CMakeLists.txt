railopt_kind(ride_test SOURCES ride_test_kind.cc ride_test_section.cc ride_test_study.cc ride_test_case.cc
  DEPS railopt_data railopt_signal railopt_ride)
