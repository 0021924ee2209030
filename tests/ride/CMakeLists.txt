railopt_domain_tests(ride spectrum_test.cc iso2631_test.cc sperling_test.cc en12299_test.cc)
