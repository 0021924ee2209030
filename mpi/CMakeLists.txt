# The MPI transport of distributed design studies (docs/distributed.md): a
# plugin the railopt executable loads (dlopen) only when an MPI launcher
# started it, so the single-process path has no MPI dependency at run time.
# It implements include/railopt/runner/cluster/transport.h and holds no logic of the runner's.
add_library(railopt_mpi MODULE mpi_transport.cc)
target_include_directories(railopt_mpi PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(railopt_mpi PRIVATE MPI::MPI_CXX railopt_options)
# Beside the executable in the build tree; P/lib/railopt/ when installed.
set_target_properties(railopt_mpi PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS railopt_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/railopt)
