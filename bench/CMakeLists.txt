# Google Benchmark targets, one per domain: bench/<domain>/CMakeLists.txt
# (skipped when that domain's library is not part of this build).
foreach(domain pneumatic vehicle signal optim identify runner)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${domain}/CMakeLists.txt AND TARGET railopt_${domain})
    add_subdirectory(${domain})
  endif()
endforeach()
# The peer comparisons (numpy, scipy) read the car through an exporter.
if(TARGET railopt_vehicle)
  add_subdirectory(peers)
endif()
