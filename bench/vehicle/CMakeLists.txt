add_executable(vehicle_bench vehicle_bench.cc)
target_link_libraries(vehicle_bench PRIVATE railopt_vehicle benchmark::benchmark railopt_options)
add_executable(vehicle_pneumatic_bench pneumatic_car_bench.cc)
target_link_libraries(vehicle_pneumatic_bench PRIVATE railopt_vehicle benchmark::benchmark
  railopt_options)
add_executable(vehicle_time_bench vehicle_time_bench.cc)
target_link_libraries(vehicle_time_bench PRIVATE railopt_vehicle benchmark::benchmark
  railopt_options)
# The eigenvalue solver against LAPACK (results/eigen-solver.md): reference
# LAPACK from liblapack-dev (scripts/install-deps.sh), the bench only; the
# library keeps the hand-written solver, the faster one.
find_package(LAPACK)
if(LAPACK_FOUND)
  add_executable(vehicle_eigen_solver_bench eigen_solver_bench.cc)
  target_link_libraries(vehicle_eigen_solver_bench PRIVATE railopt_vehicle LAPACK::LAPACK
    benchmark::benchmark railopt_options)
endif()
