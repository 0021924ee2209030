railopt_domain_tests(track track_psd_test.cc)
