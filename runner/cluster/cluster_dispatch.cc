#include <railopt/runner/cluster/cluster_dispatch.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include <railopt/core/error.h>

namespace railopt::runner {
namespace {

using Json = nlohmann::json;

enum Tag : int { kHello = 1, kProblem = 2, kWork = 3, kResult = 4, kStop = 5, kError = 6 };

// Chunks of a batch: about four per worker, so that a worker that draws slow
// designs (evaluation times differ by 10x) leaves the rest to the others, and
// at most 64 points, so that no worker holds a long tail alone.
size_t ChunkSize(size_t points, size_t workers) {
  const size_t share = (points + 4 * workers - 1) / (4 * std::max<size_t>(workers, 1));
  return std::clamp<size_t>(share, 1, 64);
}

// A chunk in flight per worker, and one queued behind it so that the worker
// never waits for rank 0 between chunks.
constexpr int kChunksPerWorker = 2;

}  // namespace

struct TransportCluster::Task {
  std::vector<std::vector<double>> points;
  std::vector<optim::FitnessResult> results;
  std::shared_ptr<const Metrics::NameList> names;
  std::function<bool()> stop;
  double timeout_s = 0.0;
  int problem = 0;
  size_t remaining = 0;
};

TransportCluster::TransportCluster(MessageTransport* transport, const WorkerIdentity& own)
    : transport_(transport), own_version_(own.version) {
  for (int joined = 1; joined < transport_->size(); ++joined) {
    int source = 0, tag = 0;
    std::vector<std::uint8_t> bytes;
    transport_->Receive(&source, &tag, &bytes);
    const Json hello = Json::from_cbor(bytes);
    workers_.push_back({source, hello.at("threads").get<int>(), 0});
    if (hello.at("version") != own.version || hello.at("binary") != own.binary_hash) {
      strangers_.push_back(std::to_string(source) + " (" + hello.at("version").get<std::string>() +
                           ")");
    }
  }
  std::sort(workers_.begin(), workers_.end(),
            [](const Worker& a, const Worker& b) { return a.rank < b.rank; });
}

void TransportCluster::CheckBuilds() const {
  if (strangers_.empty()) return;
  std::string ranks;
  for (const auto& s : strangers_) ranks += (ranks.empty() ? "" : ", ") + s;
  throw UserError("the ranks of this MPI job run different railopt builds: rank 0 runs " +
                  own_version_ + "; another build (or the same version built anew) runs on rank " +
                  ranks);
}

int TransportCluster::ProblemId(const std::vector<std::uint8_t>& definition) {
  const std::string key(definition.begin(), definition.end());
  const auto known = problems_.find(key);
  if (known != problems_.end()) return known->second;
  const int id = static_cast<int>(problems_.size());
  problems_.emplace(key, id);
  const auto message = Json::to_cbor(Json{{"id", id}, {"definition", Json::binary(definition)}});
  for (const auto& worker : workers_) transport_->Send(worker.rank, kProblem, message);
  return id;
}

bool TransportCluster::Dispatch() {
  bool moved = false;
  while (!queue_.empty()) {
    auto worker = std::min_element(
        workers_.begin(), workers_.end(),
        [](const Worker& a, const Worker& b) { return a.in_flight < b.in_flight; });
    if (worker == workers_.end() || worker->in_flight >= kChunksPerWorker) break;
    const Chunk chunk = queue_.front();
    queue_.pop_front();
    moved = true;
    Task& task = *chunk.task;
    if (task.stop()) {  // a stopped study sends nothing more
      for (size_t i = chunk.begin; i < chunk.end; ++i) {
        task.results[i] = optim::FitnessResult::NotEvaluated();
      }
      task.remaining -= chunk.end - chunk.begin;
      continue;
    }
    const std::vector<std::vector<double>> points(task.points.begin() + chunk.begin,
                                                  task.points.begin() + chunk.end);
    const std::int64_t id = next_chunk_++;
    transport_->Send(worker->rank, kWork,
                     Json::to_cbor(Json{{"problem", task.problem},
                                        {"chunk", id},
                                        {"timeout_s", task.timeout_s},
                                        {"points", points}}));
    ++worker->in_flight;
    in_flight_.emplace(id, chunk);
  }
  return moved;
}

bool TransportCluster::Gather() {
  bool moved = false;
  int source = 0, tag = 0;
  std::vector<std::uint8_t> bytes;
  while (transport_->Poll(&source, &tag, &bytes)) {
    moved = true;
    const Json message = Json::from_cbor(bytes);
    const auto found = in_flight_.find(message.at("chunk").get<std::int64_t>());
    if (found == in_flight_.end()) continue;
    const Chunk chunk = found->second;
    in_flight_.erase(found);
    for (auto& worker : workers_) {
      if (worker.rank == source) --worker.in_flight;
    }
    Task& task = *chunk.task;
    if (tag == kResult) {
      auto results = ResultsFromBytes(message.at("results").get_binary(), task.names, source);
      for (size_t i = 0; i < results.size(); ++i)
        task.results[chunk.begin + i] = std::move(results[i]);
    } else {  // kError: the worker could not evaluate the chunk at all
      for (size_t i = chunk.begin; i < chunk.end; ++i) {
        task.results[i] = optim::FitnessResult::Failed(
            EvaluationStatus::kInfeasibleDesign,
            "worker " + std::to_string(source) + ": " + message.at("error").get<std::string>());
      }
    }
    task.remaining -= chunk.end - chunk.begin;
  }
  return moved;
}

bool TransportCluster::Progress() {
  const bool dispatched = Dispatch();
  const bool gathered = Gather();
  return dispatched || gathered;
}

std::vector<optim::FitnessResult> TransportCluster::Evaluate(
    const std::vector<std::uint8_t>& definition,
    const std::shared_ptr<const Metrics::NameList>& metric_names,
    const std::vector<std::vector<double>>& points, double evaluation_timeout_s,
    const std::function<bool()>& stop) {
  Task task;
  task.points = points;
  task.results.resize(points.size());
  task.names = metric_names;
  task.stop = stop;
  task.timeout_s = evaluation_timeout_s;
  task.remaining = points.size();
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    task.problem = ProblemId(definition);
    const size_t size = ChunkSize(points.size(), workers_.size());
    for (size_t begin = 0; begin < points.size(); begin += size) {
      queue_.push_back({&task, begin, std::min(points.size(), begin + size)});
    }
  }
  // Every waiting caller moves everyone's work along: whoever holds the lock
  // sends and receives for all tasks. Idle, it backs off from 20 us to 1 ms,
  // so that rank 0 leaves the core to a worker that shares it.
  auto pause = std::chrono::microseconds(20);
  for (;;) {
    bool moved = false;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      moved = Progress();
      if (task.remaining == 0) break;
    }
    pause = moved ? std::chrono::microseconds(20)
                  : std::min(2 * pause, std::chrono::microseconds(1000));
    if (!moved) std::this_thread::sleep_for(pause);
  }
  return std::move(task.results);
}

void TransportCluster::Stop(int exit_code) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto message = Json::to_cbor(Json{{"exit_code", exit_code}});
  for (const auto& worker : workers_) transport_->Send(worker.rank, kStop, message);
}

int ServeEvaluations(MessageTransport* transport, const WorkerIdentity& own) {
  transport->Send(
      0, kHello,
      Json::to_cbor(
          Json{{"version", own.version}, {"binary", own.binary_hash}, {"threads", own.threads}}));
  std::map<int, std::unique_ptr<WorkerProblem>> problems;
  std::map<int, std::string> broken;  // problems this build cannot rebuild, and why
  for (;;) {
    int source = 0, tag = 0;
    std::vector<std::uint8_t> bytes;
    transport->Receive(&source, &tag, &bytes);
    const Json message = Json::from_cbor(bytes);
    if (tag == kStop) return message.at("exit_code").get<int>();
    if (tag == kProblem) {
      const int id = message.at("id");
      try {
        problems[id] = std::make_unique<WorkerProblem>(message.at("definition").get_binary());
      } catch (const std::exception& error) {
        broken[id] = error.what();
      }
      continue;
    }
    if (tag != kWork) continue;
    const int id = message.at("problem");
    const auto chunk = message.at("chunk").get<std::int64_t>();
    const auto problem = problems.find(id);
    if (problem == problems.end()) {
      transport->Send(0, kError, Json::to_cbor(Json{{"chunk", chunk}, {"error", broken[id]}}));
      continue;
    }
    const auto points = message.at("points").get<std::vector<std::vector<double>>>();
    auto results =
        problem->second->EvaluateChunk(points, message.at("timeout_s").get<double>(), own.threads);
    transport->Send(
        0, kResult,
        Json::to_cbor(Json{{"chunk", chunk}, {"results", Json::binary(std::move(results))}}));
  }
}

}  // namespace railopt::runner
