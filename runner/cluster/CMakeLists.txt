# Distributed evaluations: the cluster interface, its dispatch over a transport,
# and the loader of the MPI plugin (mpi/).
railopt_upper_library(railopt_cluster
  SOURCES cluster.cc cluster_dispatch.cc distributed.cc
  DEPS railopt_runner_base railopt_optim railopt_model OpenMP::OpenMP_CXX Threads::Threads
       ${CMAKE_DL_LIBS})
