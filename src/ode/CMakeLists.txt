# Time integration: fixed-step RK4 (continuous, and DYSYS' sampled structure), the
# exponential (Lawson) RK4 of a system with a stiff linear part, and an
# error-controlled Dormand-Prince 5(4) integrator from Boost.Odeint. Header templates
# plus the non-template statistics/options code.
railopt_core_library(railopt_ode
  SOURCES integration.cc linear_part_rk4.cc
  DEPS railopt_core Boost::headers Eigen3::Eigen)
