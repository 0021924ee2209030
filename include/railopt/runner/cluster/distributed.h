// A run started by an MPI launcher (mpirun, srun): rank 0 runs the command and
// owns every study (its algorithm and its recorder); the other ranks serve its
// evaluations. Started before the command line is parsed (MPI may rewrite
// argv); a plain run (no launcher, or one rank) has no DistributedRun and
// loads no MPI library (docs/distributed.md).
#pragma once

#include <memory>

#include <railopt/runner/cluster/cluster_dispatch.h>
#include <railopt/runner/cluster/transport.h>

namespace railopt::runner {

class DistributedRun {
 public:
  // nullptr when no MPI launcher started this process with more than one rank.
  // Throws UserError when one did but the MPI plugin cannot be loaded or started.
  static std::unique_ptr<DistributedRun> Start(int* argc, char*** argv);
  ~DistributedRun();

  bool is_worker() const { return transport_->rank() != 0; }
  int rank() const { return transport_->rank(); }
  int size() const { return transport_->size(); }
  // A worker: serves evaluations with `threads` threads (0: all cores) until
  // rank 0 ends the run; returns its exit code.
  int Serve(int threads);
  // Rank 0: waits for every worker and checks that all run this build
  // (UserError otherwise), then makes studies evaluate on them.
  void Activate();
  // Rank 0: ends the run on every rank with `exit_code`. Every rank then leaves MPI.
  void Finish(int exit_code);

 private:
  DistributedRun(void* library, std::unique_ptr<MessageTransport> transport);
  void* library_;
  std::unique_ptr<MessageTransport> transport_;
  std::unique_ptr<TransportCluster> cluster_;
  bool finished_ = false;
};

// The identity of this process's build (version and executable hash).
WorkerIdentity OwnIdentity(int threads);

}  // namespace railopt::runner
