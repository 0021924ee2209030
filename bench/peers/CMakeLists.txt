# The peers of bench/peers/README.md: the exporter the numpy and scipy
# implementations read the car from, and their agreement test.
add_executable(peers_export peers_export.cc)
target_link_libraries(peers_export PRIVATE railopt_vehicle railopt_options)
if(RAILOPT_BUILD_TESTS AND EXISTS /usr/bin/python3)
  # The 1e-6 (frequency loop) and 0.5 % (time domain) agreements on short cases;
  # needs numpy and scipy in /usr/bin/python3.
  add_test(NAME peers_agreement
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/peers.py check
                   --exporter $<TARGET_FILE:peers_export>)
  set_tests_properties(peers_agreement PROPERTIES LABELS "peers" TIMEOUT 300)
endif()
