// The runner's side of a distributed run, over any MessageTransport:
// TransportCluster on rank 0 (the study's evaluations sent to the workers in
// chunks, handed out as workers become free) and ServeEvaluations on the other
// ranks. No MPI here: the transport is a plugin (include/railopt/runner/cluster/transport.h), and
// the tests drive both sides over an in-process transport.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <railopt/runner/cluster/cluster.h>
#include <railopt/runner/cluster/transport.h>

namespace railopt::runner {

// The identity a worker reports when it joins: rank 0 refuses a run whose
// ranks run different builds.
struct WorkerIdentity {
  std::string version;            // VersionString()
  std::uint64_t binary_hash = 0;  // of the executable's bytes
  int threads = 1;
};

class TransportCluster final : public EvaluationCluster {
 public:
  // Waits for every worker's greeting.
  TransportCluster(MessageTransport* transport, const WorkerIdentity& own);
  // Throws UserError, naming the ranks, when a worker runs another build than
  // rank 0 (the cluster can still Stop() them).
  void CheckBuilds() const;

  std::vector<optim::FitnessResult> Evaluate(
      const std::vector<std::uint8_t>& definition,
      const std::shared_ptr<const Metrics::NameList>& metric_names,
      const std::vector<std::vector<double>>& points, double evaluation_timeout_s,
      const std::function<bool()>& stop) override;
  int workers() const override { return static_cast<int>(workers_.size()); }
  // Ends the run on every worker: they exit with `exit_code`.
  void Stop(int exit_code);

  struct Task;  // one Evaluate call (cluster_dispatch.cc)

 private:
  struct Chunk {
    Task* task = nullptr;
    size_t begin = 0, end = 0;
  };
  struct Worker {
    int rank = 0;
    int threads = 1;
    int in_flight = 0;
  };
  int ProblemId(const std::vector<std::uint8_t>& definition);
  bool Progress();  // under mutex_: dispatches and receives; true if anything moved
  bool Dispatch();
  bool Gather();

  MessageTransport* transport_;
  std::string own_version_;
  std::vector<std::string> strangers_;  // "RANK (VERSION)" of workers of another build
  std::mutex mutex_;
  std::vector<Worker> workers_;
  std::map<std::string, int> problems_;  // by the definition's bytes
  std::deque<Chunk> queue_;
  std::map<std::int64_t, Chunk> in_flight_;
  std::int64_t next_chunk_ = 0;
};

// A worker: greets rank 0 with `own`, then evaluates what it is sent until
// rank 0 stops the run. Returns the exit code rank 0 gave.
int ServeEvaluations(MessageTransport* transport, const WorkerIdentity& own);

}  // namespace railopt::runner
