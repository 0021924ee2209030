# NSGA-II and Pareto machinery overhead: cost per evaluation of the
# algorithm itself on a trivial problem, and a 20,000-evaluation study of a
# 0.5 ms model on every core.
add_executable(railopt_optim_bench nsga2_bench.cc)
target_include_directories(railopt_optim_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/optim)
target_link_libraries(railopt_optim_bench PRIVATE railopt_optim benchmark::benchmark
  railopt_options)
