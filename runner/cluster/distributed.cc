#include <railopt/runner/cluster/distributed.h>

#include <dlfcn.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <railopt/core/error.h>
#include <railopt/optim/batch_evaluator.h>
#include <railopt/runner/base/version_info.h>

namespace railopt::runner {
namespace {

namespace fs = std::filesystem;

// The world size an MPI launcher gives its processes: OpenMPI's mpirun,
// MPICH's hydra and Slurm's PMI set these. 0: not started by a launcher.
int LauncherWorldSize() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "SLURM_NTASKS"}) {
    if (const char* value = std::getenv(name)) return std::atoi(value);
  }
  return 0;
}

fs::path ExecutableDirectory() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path(".") : self.parent_path();
}

// RAILOPT_MPI_PLUGIN, else beside the executable (the build tree), else
// P/lib/railopt/ of an installed P/bin/railopt.
fs::path PluginPath() {
  if (const char* path = std::getenv("RAILOPT_MPI_PLUGIN")) return path;
  const fs::path here = ExecutableDirectory();
  const std::array<fs::path, 2> candidates = {
      here / "librailopt_mpi.so", here / ".." / "lib" / "railopt" / "librailopt_mpi.so"};
  for (const auto& candidate : candidates) {
    if (fs::exists(candidate)) return candidate;
  }
  return here / "librailopt_mpi.so";
}

// FNV-1a over the executable's bytes: two copies of one build agree, two
// builds (even of one version) do not.
std::uint64_t ExecutableHash() {
  std::ifstream file("/proc/self/exe", std::ios::binary);
  std::uint64_t hash = 1469598103934665603ull;
  std::array<char, 1 << 16> buffer{};
  while (file.read(buffer.data(), buffer.size()) || file.gcount() > 0) {
    for (std::streamsize i = 0; i < file.gcount(); ++i) {
      hash = (hash ^ static_cast<unsigned char>(buffer[static_cast<size_t>(i)])) * 1099511628211ull;
    }
  }
  return hash;
}

}  // namespace

WorkerIdentity OwnIdentity(int threads) {
  return {VersionString(), ExecutableHash(), optim::ResolveThreads(threads)};
}

std::unique_ptr<DistributedRun> DistributedRun::Start(int* argc, char*** argv) {
  if (LauncherWorldSize() <= 1) return nullptr;
  const fs::path path = PluginPath();
  // RTLD_GLOBAL: the MPI library loads plugins of its own that need its symbols.
  // RTLD_DEEPBIND: the plugin binds MPI_* to its own libmpi first, not to the
  // MPI stubs of sequential MUMPS (libdmumps_seq, through Ipopt) already loaded
  // with the executable, which answer rank 0 of 1 to every process.
  void* library = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL | RTLD_DEEPBIND);
  if (library == nullptr) {
    throw UserError(
        "railopt was started by an MPI launcher, but its MPI support cannot be loaded (" +
        std::string(dlerror()) + "); build with MPI (libopenmpi-dev) or run without mpirun");
  }
  auto factory = reinterpret_cast<TransportFactory>(dlsym(library, kTransportFactorySymbol));
  if (factory == nullptr) {
    dlclose(library);
    throw UserError(path.string() + " is not railopt's MPI plugin");
  }
  std::array<char, 512> error{};
  std::unique_ptr<MessageTransport> transport(factory(argc, argv, error.data(), error.size()));
  if (!transport) throw UserError(std::string("MPI: ") + error.data());
  return std::unique_ptr<DistributedRun>(new DistributedRun(library, std::move(transport)));
}

DistributedRun::DistributedRun(void* library, std::unique_ptr<MessageTransport> transport)
    : library_(library), transport_(std::move(transport)) {}

DistributedRun::~DistributedRun() {
  if (!finished_) transport_->Finalize();
  transport_.reset();
  // The MPI library stays loaded: unloading it after MPI_Finalize is not safe.
  (void)library_;
}

int DistributedRun::Serve(int threads) {
  const int code = ServeEvaluations(transport_.get(), OwnIdentity(threads));
  transport_->Finalize();
  finished_ = true;
  return code;
}

void DistributedRun::Activate() {
  cluster_ = std::make_unique<TransportCluster>(transport_.get(), OwnIdentity(1));
  cluster_->CheckBuilds();
  SetActiveCluster(cluster_.get());
}

void DistributedRun::Finish(int exit_code) {
  SetActiveCluster(nullptr);
  // Before Activate() (a command-line error): take the workers' greetings, then stop them.
  if (!cluster_) cluster_ = std::make_unique<TransportCluster>(transport_.get(), OwnIdentity(1));
  cluster_->Stop(exit_code);
  transport_->Finalize();
  finished_ = true;
}

}  // namespace railopt::runner
