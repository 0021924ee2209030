#include "sweep_runner.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <memory>
#include <regex>
#include <thread>

#include <railopt/core/error.h>

namespace railopt::robustness {
namespace {

using Clock = std::chrono::steady_clock;

// What the crash and hang reports read: per worker, the reproduction line of
// the design it is evaluating and when it started. Written by the worker
// before each design; read only on the way down (signal handler, watchdog).
struct InFlight {
  std::atomic<long> design{-1};
  std::atomic<long long> started_ns{0};
  std::string line;  // reserved up front: the handler must not allocate
};
constexpr int kMaxThreads = 64;
InFlight g_in_flight[kMaxThreads];
std::atomic<int> g_workers{0};

void WriteAll(const char* text, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(STDERR_FILENO, text, size);
    if (n <= 0) return;
    text += n;
    size -= static_cast<size_t>(n);
  }
}

void WriteAll(const char* text) { WriteAll(text, std::strlen(text)); }

void ReportInFlight(const char* what) {
  for (int t = 0; t < g_workers.load(); ++t) {
    if (g_in_flight[t].design.load() < 0) continue;
    WriteAll("\n[robustness] ");
    WriteAll(what);
    WriteAll(" with this design in flight; re-run it with:\n  ");
    WriteAll(g_in_flight[t].line.data(), g_in_flight[t].line.size());
    WriteAll("\n");
  }
}

extern "C" void OnFatalSignal(int signal) {
  ReportInFlight(signal == SIGABRT ? "abort" : "fatal signal");
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

// Signal handlers for the sweep's lifetime (restored by the destructor).
class CrashReporter {
 public:
  CrashReporter() {
    for (int s : kSignals) previous_[Index(s)] = std::signal(s, OnFatalSignal);
  }
  ~CrashReporter() {
    for (int s : kSignals) std::signal(s, previous_[Index(s)]);
  }
  CrashReporter(const CrashReporter&) = delete;
  CrashReporter& operator=(const CrashReporter&) = delete;

 private:
  static constexpr int kSignals[] = {SIGABRT, SIGSEGV, SIGFPE, SIGBUS, SIGILL};
  static size_t Index(int s) {
    return static_cast<size_t>(std::find(std::begin(kSignals), std::end(kSignals), s) -
                               std::begin(kSignals));
  }
  void (*previous_[std::size(kSignals)])(int) = {};
};

long long NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

bool TablesFinite(const std::vector<Table>& tables, std::string* bad) {
  for (const Table& t : tables) {
    if (t.data.size() != t.columns.size()) {
      *bad = "table " + t.name + " has " + std::to_string(t.data.size()) + " columns of data for " +
             std::to_string(t.columns.size()) + " names";
      return false;
    }
    for (size_t c = 0; c < t.data.size(); ++c)
      for (size_t r = 0; r < t.data[c].size(); ++r)
        if (!std::isfinite(t.data[c][r])) {
          *bad = "table " + t.name + " column " + t.columns[c] + " row " + std::to_string(r) +
                 " is not finite";
          return false;
        }
  }
  return true;
}

// The verdict on an evaluation that returned.
Outcome Judge(const Model& model, const Evaluation& ev) {
  Outcome out;
  out.status = ev.status;
  if (!ev.ok()) {
    out.kind = ev.reason.empty() ? Outcome::Kind::kDefect : Outcome::Kind::kFailed;
    out.reason = ev.reason.empty()
                     ? std::string("failed (") + ToString(ev.status) + ") with an empty reason"
                     : ev.reason;
    return out;
  }
  std::string bad;
  if (!ev.metrics.AllFinite(&bad)) {
    out.reason = "ok result with metric " + bad + " not finite";
    return out;
  }
  if (ev.metrics.size() != model.metric_names().size()) {
    out.reason = "ok result with " + std::to_string(ev.metrics.size()) + " metrics of " +
                 std::to_string(model.metric_names().size()) + " declared";
    return out;
  }
  if (!TablesFinite(ev.tables, &bad)) {
    out.reason = "ok result with " + bad;
    return out;
  }
  out.kind = Outcome::Kind::kOk;
  return out;
}

// Validate, then Evaluate, as the batch evaluator calls a model: a UserError
// from either is the documented failure of a design whose values are valid
// one by one but not together; every other exception is a defect.
Outcome EvaluateDesign(const Model& model, ParameterSet ps, const Design& design,
                       bool record_tables) {
  Outcome out;
  const SourceLocation where{"<robustness sweep>", 0};
  try {
    for (const auto& [key, value] : design) ps.Set(key, value, where);
  } catch (const UserError& e) {
    out.reason = std::string("sampled value out of its key's range: ") + e.what();
    return out;
  }
  try {
    model.Validate(ps);
  } catch (const UserError& e) {
    out.kind = Outcome::Kind::kRejected;
    out.status = EvaluationStatus::kInfeasibleDesign;
    out.reason = "Validate: " + e.key() + ": " + e.message();
    return out;
  } catch (const std::exception& e) {
    out.reason = std::string("exception escaped Validate: ") + e.what();
    return out;
  }
  try {
    return Judge(model, model.Evaluate(ps, EvaluationOptions{record_tables}));
  } catch (const UserError& e) {
    out.kind = Outcome::Kind::kRejected;
    out.status = EvaluationStatus::kInfeasibleDesign;
    out.reason = "Evaluate: " + e.key() + ": " + e.message();
  } catch (const std::exception& e) {
    out.reason = std::string("exception escaped Evaluate: ") + e.what();
  } catch (...) {
    out.reason = "a non-standard exception escaped Evaluate";
  }
  return out;
}

// Aborts (reporting the design) when one design runs longer than allowed.
void Watchdog(const std::atomic<bool>* done, double hang_seconds) {
  const auto limit = static_cast<long long>(hang_seconds * 1e9);
  while (!done->load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    for (int t = 0; t < g_workers.load(); ++t) {
      if (g_in_flight[t].design.load() < 0) continue;
      if (NowNs() - g_in_flight[t].started_ns.load() > limit) {
        WriteAll("\n[robustness] a design exceeded the hang limit\n");
        std::abort();  // the handler prints every design in flight
      }
    }
  }
}

}  // namespace

const char* ToString(Outcome::Kind kind) {
  switch (kind) {
    case Outcome::Kind::kOk:
      return "ok";
    case Outcome::Kind::kFailed:
      return "failed";
    case Outcome::Kind::kRejected:
      return "rejected";
    case Outcome::Kind::kDefect:
      return "defect";
  }
  return "?";
}

std::vector<Outcome> RunSweep(const Model& model, const ParameterSet& base,
                              const std::vector<Design>& designs, const SweepOptions& options) {
  int threads = std::clamp(options.threads, 1, kMaxThreads);
  if (model.thread_safety() == ThreadSafety::kNone) threads = 1;
  // kBasic: one instance per thread; kConstant: the one instance is shared.
  std::vector<std::unique_ptr<Model>> clones;
  if (model.thread_safety() == ThreadSafety::kBasic)
    for (int t = 0; t < threads; ++t) clones.push_back(model.Clone());
  std::vector<Outcome> outcomes(designs.size());
  std::atomic<size_t> next{0};
  for (int t = 0; t < threads; ++t) {
    g_in_flight[t].design = -1;
    g_in_flight[t].line.reserve(1 << 16);
  }
  g_workers = threads;
  const CrashReporter reporter;
  std::atomic<bool> done{false};
  std::thread watchdog(Watchdog, &done, options.hang_seconds);
  auto work = [&](int t) {
    const Model& m = clones.empty() ? model : *clones[static_cast<size_t>(t)];
    InFlight& slot = g_in_flight[t];
    for (size_t i = next++; i < designs.size(); i = next++) {
      const std::string line = "railopt run " + options.study + " " + SetArguments(designs[i]);
      slot.line.assign(line, 0, std::min(line.size(), slot.line.capacity()));
      slot.started_ns = NowNs();
      slot.design = static_cast<long>(i);
      const int every = options.record_tables_every;
      const bool tables = every > 0 && (i + 1) % static_cast<size_t>(every) == 0;
      const auto start = Clock::now();
      outcomes[i] = EvaluateDesign(m, base, designs[i], tables);
      outcomes[i].seconds = std::chrono::duration<double>(Clock::now() - start).count();
      slot.design = -1;
    }
  };
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t) workers.emplace_back(work, t);
  for (std::thread& w : workers) w.join();
  done = true;
  watchdog.join();
  g_workers = 0;
  return outcomes;
}

std::string ReasonTemplate(const std::string& reason) {
  // A number not part of a name ("amplitude_1", "iso6358" keep their digits).
  static const std::regex number(R"((^|[^A-Za-z_\d.])[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  std::string text = std::regex_replace(reason, number, "$1#");
  return text.size() > 160 ? text.substr(0, 157) + "..." : text;
}

}  // namespace railopt::robustness
