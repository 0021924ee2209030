railopt_domain_tests(ode rk4_test.cc adaptive_test.cc)
