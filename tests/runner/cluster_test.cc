// Distributed studies without MPI: rank 0's TransportCluster and workers
// serving it, over an in-process transport (one thread per rank). Every
// algorithm must give the result and the recorded cases of the plain run.
#include <gtest/gtest.h>

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <tuple>

#include <railopt/runner/cluster/cluster.h>
#include <railopt/runner/cluster/cluster_dispatch.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>

#include "test_files.h"

namespace railopt::runner {
namespace {

using railopt::testing::TempDir;

// Mailboxes of an in-process job of `size` ranks.
class Mailboxes {
 public:
  explicit Mailboxes(int size) : boxes_(static_cast<size_t>(size)) {}
  struct Message {
    int source, tag;
    std::vector<std::uint8_t> bytes;
  };
  void Put(int destination, Message message) {
    Box& box = boxes_[static_cast<size_t>(destination)];
    {
      const std::lock_guard<std::mutex> lock(box.mutex);
      box.messages.push_back(std::move(message));
    }
    box.ready.notify_one();
  }
  bool Take(int rank, bool wait, Message* message) {
    Box& box = boxes_[static_cast<size_t>(rank)];
    std::unique_lock<std::mutex> lock(box.mutex);
    if (wait) box.ready.wait(lock, [&] { return !box.messages.empty(); });
    if (box.messages.empty()) return false;
    *message = std::move(box.messages.front());
    box.messages.pop_front();
    return true;
  }
  int size() const { return static_cast<int>(boxes_.size()); }

 private:
  struct Box {
    std::mutex mutex;
    std::condition_variable ready;
    std::deque<Message> messages;
  };
  std::vector<Box> boxes_;
};

class InProcessTransport final : public MessageTransport {
 public:
  InProcessTransport(Mailboxes* boxes, int rank) : boxes_(boxes), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return boxes_->size(); }
  void Send(int destination, int tag, std::vector<std::uint8_t> bytes) override {
    boxes_->Put(destination, {rank_, tag, std::move(bytes)});
  }
  bool Poll(int* source, int* tag, std::vector<std::uint8_t>* bytes) override {
    return Take(false, source, tag, bytes);
  }
  void Receive(int* source, int* tag, std::vector<std::uint8_t>* bytes) override {
    Take(true, source, tag, bytes);
  }
  void Finalize() override {}

 private:
  bool Take(bool wait, int* source, int* tag, std::vector<std::uint8_t>* bytes) {
    Mailboxes::Message message;
    if (!boxes_->Take(rank_, wait, &message)) return false;
    std::tie(*source, *tag, *bytes) = std::tie(message.source, message.tag, message.bytes);
    return true;
  }
  Mailboxes* boxes_;
  int rank_;
};

// Runs `study` with `workers` in-process workers of `threads` threads each
// (0: the plain single-process run) and returns its JSON document.
nlohmann::json RunOn(int workers, int threads, const std::string& study, const std::string& out) {
  RunOptions options;
  options.show_progress = false;
  options.out_dir = out;
  options.threads = 1;
  if (workers == 0) return ToJson(RunStudy(study, options));
  Mailboxes boxes(workers + 1);
  std::vector<std::unique_ptr<InProcessTransport>> transports;
  for (int rank = 0; rank <= workers; ++rank) {
    transports.push_back(std::make_unique<InProcessTransport>(&boxes, rank));
  }
  std::vector<std::thread> serving;
  std::vector<int> codes(static_cast<size_t>(workers), -1);
  for (int rank = 1; rank <= workers; ++rank) {
    serving.emplace_back([&, rank] {
      codes[static_cast<size_t>(rank - 1)] =
          ServeEvaluations(transports[static_cast<size_t>(rank)].get(), {"test", 1, threads});
    });
  }
  TransportCluster cluster(transports[0].get(), {"test", 1, 1});
  cluster.CheckBuilds();
  SetActiveCluster(&cluster);
  nlohmann::json document;
  try {
    document = ToJson(RunStudy(study, options));
  } catch (...) {
    SetActiveCluster(nullptr);
    cluster.Stop(3);
    for (auto& t : serving) t.join();
    throw;
  }
  SetActiveCluster(nullptr);
  cluster.Stop(7);
  for (auto& t : serving) t.join();
  for (int code : codes) EXPECT_EQ(code, 7);
  return document;
}

// The summary without what differs between runs (times, the recorder's counters).
nlohmann::json Comparable(nlohmann::json document) {
  auto& summary = document["summary"];
  for (const char* key : {"wall_time_s", "recorder"}) summary.erase(key);
  for (auto it = summary.begin(); it != summary.end();) {
    const std::string key = it.key();
    it = key.size() > 2 && key.compare(key.size() - 2, 2, "_s") == 0 ? summary.erase(it)
                                                                     : std::next(it);
  }
  for (auto& c : document["cases"]) c.erase("wall_time_s");
  return document;
}

void ExpectSameOnAnyCluster(const std::string& name, const std::string& text) {
  TempDir dir;
  const auto study = railopt::testing::WriteOscillatorStudy(dir, name, text);
  const auto plain = Comparable(RunOn(0, 1, study, dir.path() + "/plain"));
  for (const auto& [workers, threads] : {std::pair{1, 1}, std::pair{2, 2}, std::pair{3, 1}}) {
    const std::string out = dir.path() + "/w" + std::to_string(workers);
    EXPECT_EQ(Comparable(RunOn(workers, threads, study, out)), plain)
        << name << " on " << workers << " workers of " << threads << " threads";
  }
}

TEST(Cluster, GridSweepIsTheSameOnAnyNumberOfWorkers) {
  ExpectSameOnAnyCluster("sweep.toml", railopt::testing::OscillatorGridSweep(7, 5));
}

TEST(Cluster, Nsga2IsTheSameOnAnyNumberOfWorkers) {
  ExpectSameOnAnyCluster("nsga2.toml", railopt::testing::OscillatorPareto(
                                           "nsga2", "reference_point = [10.0, 2.0]\n", ""));
}

TEST(Cluster, EpsilonConstraintIsTheSameOnAnyNumberOfWorkers) {
  ExpectSameOnAnyCluster("eps.toml",
                         railopt::testing::OscillatorPareto("epsilon", "", "levels = 4\n"));
}

TEST(Cluster, MultiStartCobylaIsTheSameOnAnyNumberOfWorkers) {
  ExpectSameOnAnyCluster("opt.toml",
                         railopt::testing::OscillatorOptimize("# cobyla\n", 10.0, 4, 400));
}

// Over scenarios the cluster evaluates (design, scenario) pairs: the same
// cases, each with every scenario's metrics, as the plain run.
TEST(Cluster, ScenarioStudiesAreTheSameOnAnyNumberOfWorkers) {
  const std::string scenarios = railopt::testing::kOscillatorMassScenarios;
  ExpectSameOnAnyCluster("sweep.toml", railopt::testing::OscillatorGridSweep(7, 5) + scenarios);
  ExpectSameOnAnyCluster(
      "robust.toml", railopt::testing::OscillatorRobustDamping("max(rms_velocity_in_s)",
                                                               "max(damping_ratio)", scenarios, 3));
}

TEST(Cluster, AWorkerOfAnotherBuildIsRefusedByName) {
  Mailboxes boxes(3);
  InProcessTransport zero(&boxes, 0), one(&boxes, 1), two(&boxes, 2);
  one.Send(0, 1, nlohmann::json::to_cbor({{"version", "v1"}, {"binary", 1}, {"threads", 1}}));
  two.Send(0, 1, nlohmann::json::to_cbor({{"version", "v2"}, {"binary", 9}, {"threads", 1}}));
  const TransportCluster cluster(&zero, {"v1", 1, 1});
  try {
    cluster.CheckBuilds();
    FAIL() << "a worker of another build must be refused";
  } catch (const UserError& error) {
    EXPECT_NE(std::string(error.what()).find("rank 2 (v2)"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace railopt::runner
