railopt_test(railopt_ride_test
  SOURCES spectrum_test.cc iso2631_test.cc sperling_test.cc en12299_test.cc DEPS railopt_ride)
