# Ride-test processing speed: a 5-minute, 3-channel record at 200 Hz to PSDs,
# 1/3-octave rms and comfort indices (target: under 0.1 s).
add_executable(railopt_signal_bench ride_test_bench.cc)
target_link_libraries(railopt_signal_bench PRIVATE railopt_signal benchmark::benchmark railopt_options)
