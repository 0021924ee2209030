railopt_test(railopt_ode_test SOURCES rk4_test.cc adaptive_test.cc linear_part_rk4_test.cc DEPS railopt_ode)
