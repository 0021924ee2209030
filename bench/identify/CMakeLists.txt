# Identification speed: five parameters, two channels, two
# speeds, ~200 frequency points each.
if(TARGET railopt_identify)
  add_executable(railopt_identify_bench identify_bench.cc)
  target_include_directories(railopt_identify_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/optim)
  target_link_libraries(railopt_identify_bench PRIVATE railopt_identify benchmark::benchmark railopt_options)
endif()
