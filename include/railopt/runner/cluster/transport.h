// The message transport of a distributed run: byte messages between ranks,
// nothing more. The MPI implementation is a plugin (mpi/mpi_transport.cc,
// loaded by include/railopt/runner/cluster/distributed.h only when an MPI launcher started the
// process), so that the runner's logic (include/railopt/runner/cluster/cluster_dispatch.h) has no
// MPI dependency and a single-process run needs no MPI library.
#pragma once

#include <cstdint>
#include <vector>

namespace railopt::runner {

class MessageTransport {
 public:
  virtual ~MessageTransport() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Queues a message; returns at once (the transport keeps the bytes until sent).
  virtual void Send(int destination, int tag, std::vector<std::uint8_t> bytes) = 0;
  // A message that has arrived from any rank; false when none has.
  virtual bool Poll(int* source, int* tag, std::vector<std::uint8_t>* bytes) = 0;
  // Waits for the next message from any rank.
  virtual void Receive(int* source, int* tag, std::vector<std::uint8_t>* bytes) = 0;
  // Completes the queued sends and leaves the job (MPI_Finalize).
  virtual void Finalize() = 0;
};

// The plugin's entry point: initializes the transport (MPI_Init_thread) and
// returns it, or nullptr with a message in `error` (of `error_size` bytes).
using TransportFactory = MessageTransport* (*)(int* argc, char*** argv, char* error,
                                               int error_size);
inline constexpr const char* kTransportFactorySymbol = "railopt_create_mpi_transport";

}  // namespace railopt::runner
