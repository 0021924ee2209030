// runner::MessageTransport over MPI: non-blocking sends of byte messages, probe
// and receive of whatever arrives. MPI_THREAD_SERIALIZED: rank 0's callers
// take turns (runner/cluster/cluster_dispatch.cc holds a lock around every call).
#include <mpi.h>

#include <cstdio>
#include <list>
#include <utility>
#include <vector>

#include <railopt/runner/cluster/transport.h>

namespace {

class MpiTransport final : public railopt::runner::MessageTransport {
 public:
  MpiTransport() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void Send(int destination, int tag, std::vector<std::uint8_t> bytes) override {
    pending_.emplace_back(std::move(bytes), MPI_Request{});
    auto& [buffer, request] = pending_.back();
    MPI_Isend(buffer.data(), static_cast<int>(buffer.size()), MPI_BYTE, destination, tag,
              MPI_COMM_WORLD, &request);
    ReapSends();
  }

  bool Poll(int* source, int* tag, std::vector<std::uint8_t>* bytes) override {
    ReapSends();
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
    if (!arrived) return false;
    ReceiveProbed(status, source, tag, bytes);
    return true;
  }

  void Receive(int* source, int* tag, std::vector<std::uint8_t>* bytes) override {
    MPI_Status status;
    MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    ReceiveProbed(status, source, tag, bytes);
    ReapSends();
  }

  void Finalize() override {
    for (auto& entry : pending_) MPI_Wait(&entry.second, MPI_STATUS_IGNORE);
    pending_.clear();
    MPI_Finalize();
  }

 private:
  void ReceiveProbed(const MPI_Status& status, int* source, int* tag,
                     std::vector<std::uint8_t>* bytes) {
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    bytes->resize(static_cast<size_t>(count));
    MPI_Recv(bytes->data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    *source = status.MPI_SOURCE;
    *tag = status.MPI_TAG;
  }

  // Frees the buffers of the sends that completed.
  void ReapSends() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      MPI_Test(&it->second, &done, MPI_STATUS_IGNORE);
      it = done ? pending_.erase(it) : std::next(it);
    }
  }

  int rank_ = 0;
  int size_ = 1;
  std::list<std::pair<std::vector<std::uint8_t>, MPI_Request>> pending_;
};

}  // namespace

extern "C" railopt::runner::MessageTransport* railopt_create_mpi_transport(int* argc, char*** argv,
                                                                           char* error,
                                                                           int error_size) {
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS) {
    std::snprintf(error, static_cast<size_t>(error_size), "MPI_Init_thread failed");
    return nullptr;
  }
  if (provided < MPI_THREAD_SERIALIZED) {
    std::snprintf(error, static_cast<size_t>(error_size),
                  "the MPI library gives thread level %d, railopt needs MPI_THREAD_SERIALIZED",
                  provided);
    MPI_Finalize();
    return nullptr;
  }
  return new MpiTransport();
}
