#include "evaluation_stream.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include <railopt/runner/report/report.h>

namespace railopt::runner::report {

Design FromRecord(RecordedCase&& c, double tolerance) {
  Design d;
  d.name = "#" + std::to_string(c.id);
  d.id = c.id;
  d.inputs = std::move(c.inputs);
  d.ok = c.status == EvaluationStatus::kOk;
  d.status = ToString(c.status);
  d.reason = std::move(c.reason);
  d.metrics = std::move(c.metrics);
  d.objective = d.ok ? c.objective : kNaN;
  d.objectives = std::move(c.objectives);
  d.wall_time_s = c.wall_time_s;
  d.feasible = d.ok;
  for (double g : c.constraints) d.feasible = d.feasible && g <= tolerance;
  for (double h : c.equalities) d.feasible = d.feasible && std::fabs(h) <= tolerance;
  return d;
}

const std::vector<std::string>& HeadlineMetrics() {
  static const std::vector<std::string> kHeadline = {
      "rms_front_accel_g", "rms_rear_accel_g",    "rms_front_stroke_in", "rms_rear_stroke_in",
      "avg_power_kw",      "rms_accel_g",         "rms_stroke_in",       "avg_flow_lbm_s",
      "rms_force_lb",      "rms_displacement_in", "rms_velocity_in_s",   "natural_frequency_hz"};
  return kHeadline;
}

void EvaluationTally::Add(const Design& d) {
  ++evaluations;
  failed += d.ok ? 0 : 1;
  infeasible += d.ok && !d.feasible ? 1 : 0;
  evaluation_time_s += d.wall_time_s;
  // Consecutive cases mostly share their metric names: compared in order
  // (cheap), each name is looked up in the set once per run of equal lists.
  bool same = d.metrics.size() == names_.size();
  for (size_t i = 0; same && i < names_.size(); ++i) same = d.metrics.name(i) == names_[i];
  if (!same) {
    names_.clear();
    seen_.clear();
    for (const auto& [name, value] : d.metrics.items()) {
      names_.push_back(name);
      seen_.push_back(present_metrics.count(name) > 0);
    }
  }
  bool any = false;
  for (size_t i = 0; i < names_.size(); ++i) {
    if (Metrics::IsAbsent(d.metrics.value(i))) continue;
    any = true;
    if (!seen_[i]) {
      present_metrics.insert(names_[i]);
      seen_[i] = true;
    }
  }
  if (!any || !first_metrics.empty()) return;
  for (size_t i = 0; i < names_.size() && first_metrics.size() < 4; ++i) {
    if (!Metrics::IsAbsent(d.metrics.value(i))) first_metrics.push_back(names_[i]);
  }
}

namespace {

// Whether input vector a sorts before b, values within SameInputs' tolerance
// (1e-12 relative) counting as equal.
bool InputsBefore(const std::vector<double>& a, const std::vector<double>& b) {
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
    const double tolerance = 2e-12 * std::max({1.0, std::fabs(a[i]), std::fabs(b[i])});
    if (a[i] < b[i] - tolerance) return true;
    if (a[i] > b[i] + tolerance) return false;
  }
  return false;
}

}  // namespace

TwinMatcher::TwinMatcher(std::vector<Design>* result_cases) : cases_(result_cases) {
  if (cases_->empty()) return;
  for (const auto& [key, value] : cases_->front().inputs) keys_.push_back(key);
  for (size_t i = 0; i < cases_->size(); ++i) {
    const Design& c = (*cases_)[i];
    if (c.inputs.empty()) continue;  // matches nothing (SameInputs)
    bool same_keys = c.inputs.size() == keys_.size();
    for (size_t k = 0; same_keys && k < keys_.size(); ++k)
      same_keys = c.inputs[k].first == keys_[k];
    if (!same_keys) {
      others_.push_back(i);
      continue;
    }
    Row& row = rows_.emplace_back();
    for (const auto& [key, value] : c.inputs) row.values.push_back(value);
    row.index = i;
  }
  std::stable_sort(rows_.begin(), rows_.end(),
                   [](const Row& a, const Row& b) { return InputsBefore(a.values, b.values); });
}

void TwinMatcher::Match(const Design& recorded) {
  if (recorded.id == 0) return;
  auto take = [&](size_t index) {
    Design& c = (*cases_)[index];
    c.id = recorded.id;
    c.feasible = recorded.feasible;
    c.objective = recorded.objective;
    c.objectives = recorded.objectives;
  };
  if (!rows_.empty()) {
    Row probe;
    for (const auto& key : keys_) probe.values.push_back(recorded.Input(key));
    const auto [lo, hi] = std::equal_range(
        rows_.begin(), rows_.end(), probe,
        [](const Row& a, const Row& b) { return InputsBefore(a.values, b.values); });
    for (auto it = lo; it != hi; ++it) {
      if (!it->matched && SameInputs((*cases_)[it->index], recorded)) {
        it->matched = true;
        take(it->index);
      }
    }
  }
  for (auto it = others_.begin(); it != others_.end();) {
    if (SameInputs((*cases_)[*it], recorded)) {
      take(*it);
      it = others_.erase(it);
    } else {
      ++it;
    }
  }
}

namespace {

// splitmix64's finalizer: a bijection of the 64-bit integers that scatters
// consecutive ids.
std::uint64_t SampleKey(std::int64_t id) {
  std::uint64_t z = static_cast<std::uint64_t>(id) + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The size-th lowest key of the ids 1..last (size <= last): the ids at or
// below it are the sample.
std::uint64_t SampleThreshold(std::int64_t last, size_t size) {
  std::vector<std::uint64_t> keys(static_cast<size_t>(last));
  for (size_t i = 0; i < keys.size(); ++i) keys[i] = SampleKey(static_cast<std::int64_t>(i + 1));
  std::nth_element(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(size - 1), keys.end());
  return keys[size - 1];
}

// The `rows` lowest ok designs by one metric (then by id), a max-heap.
class LowestByMetric {
 public:
  LowestByMetric(std::string metric, size_t rows) : metric_(std::move(metric)), rows_(rows) {}
  const std::string& metric() const { return metric_; }
  void Offer(const Design& d) {
    if (!d.ok) return;
    const Rank rank{d.Metric(metric_), d.id};
    if (!std::isfinite(rank.first)) return;
    if (heap_.size() >= rows_) {
      if (!(rank < heap_.front().first)) return;
      std::pop_heap(heap_.begin(), heap_.end(), Less);
      heap_.pop_back();
    }
    heap_.emplace_back(rank, d);
    std::push_heap(heap_.begin(), heap_.end(), Less);
  }
  void MoveTo(std::vector<Design>* out) {
    for (auto& [rank, d] : heap_) out->push_back(std::move(d));
    heap_.clear();
  }

 private:
  using Rank = std::pair<double, std::int64_t>;
  using Entry = std::pair<Rank, Design>;
  static bool Less(const Entry& a, const Entry& b) { return a.first < b.first; }
  std::string metric_;
  size_t rows_;
  std::vector<Entry> heap_;
};

// The non-dominated feasible designs with finite goals seen so far (designs of
// equal goals alike, as NonDominated keeps them).
class FrontArchive {
 public:
  explicit FrontArchive(const std::vector<Goal>& goals) : goals_(goals) {}
  void Offer(const Design& d) {
    if (!d.ok || !d.feasible) return;
    std::vector<double> g;
    for (const auto& goal : goals_) {
      g.push_back(goal.Of(d));
      if (!std::isfinite(g.back())) return;
    }
    for (const auto& [other, member] : members_) {
      if (Dominates(other, g)) return;
    }
    std::erase_if(members_, [&](const auto& m) { return Dominates(g, m.first); });
    members_.emplace_back(std::move(g), d);
  }
  void MoveTo(std::vector<Design>* out) {
    for (auto& [g, d] : members_) out->push_back(std::move(d));
    members_.clear();
  }

 private:
  static bool Dominates(const std::vector<double>& a, const std::vector<double>& b) {
    bool strictly = false;
    for (size_t i = 0; i < a.size(); ++i) {
      if (a[i] > b[i]) return false;
      strictly = strictly || a[i] < b[i];
    }
    return strictly;
  }
  const std::vector<Goal>& goals_;
  std::vector<std::pair<std::vector<double>, Design>> members_;
};

// Outside the sample, what the sections search all evaluations for.
class KeptDesigns {
 public:
  KeptDesigns(const StudyFolder& f, const ReportOptions& options) : front_(f.goals) {
    rows_ = static_cast<size_t>(std::max(options.table_rows, 1));
    // The study's own front (the result document's) is drawn as it is; the
    // recorded evaluations' front is searched only without one.
    for (const auto& c : f.result_cases) want_front_ = want_front_ && c.name.rfind("front", 0) != 0;
    want_front_ = want_front_ && f.goals.size() >= 2;
    for (const auto& m : f.kind_report->GoalMetrics(f)) AddMetric(m);
    for (const auto& c : f.constraints) AddMetric(c.metric);
    for (const auto& m : HeadlineMetrics()) AddMetric(m);
    for (const auto& m : options.metrics) AddMetric(m);
  }
  // A metric the key metrics may lead with (they are chosen after the pass).
  void AddMetric(const std::string& metric) {
    if (metric.empty() || metric == "objective") return;
    for (const auto& l : lowest_) {
      if (l.metric() == metric) return;
    }
    lowest_.emplace_back(metric, rows_);
  }
  void Offer(const Design& d) {
    for (auto& l : lowest_) l.Offer(d);
    if (want_front_) front_.Offer(d);
    if (d.ok && d.feasible && std::isfinite(d.objective) && d.objective < best_) {
      best_ = d.objective;
      improvements_.push_back(d);
    }
  }
  size_t improvements() const { return improvements_.size(); }
  bool front_searched() const { return want_front_; }
  // Every kept design, in id order, once each.
  std::vector<Design> Take() {
    std::vector<Design> out = std::move(improvements_);
    for (auto& l : lowest_) l.MoveTo(&out);
    front_.MoveTo(&out);
    std::stable_sort(out.begin(), out.end(),
                     [](const Design& a, const Design& b) { return a.id < b.id; });
    out.erase(std::unique(out.begin(), out.end(),
                          [](const Design& a, const Design& b) { return a.id == b.id; }),
              out.end());
    return out;
  }

 private:
  size_t rows_ = 1;
  bool want_front_ = true;
  std::vector<LowestByMetric> lowest_;
  FrontArchive front_;
  double best_ = std::numeric_limits<double>::infinity();
  std::vector<Design> improvements_;
};

// The sample, then the kept designs it lacks, in id order.
std::vector<Design> Merge(std::vector<Design> sample, std::vector<Design> kept) {
  std::vector<std::int64_t> sample_ids;
  for (const auto& d : sample) sample_ids.push_back(d.id);
  const auto middle = static_cast<std::ptrdiff_t>(sample.size());
  for (auto& d : kept) {
    if (!std::binary_search(sample_ids.begin(), sample_ids.end(), d.id)) {
      sample.push_back(std::move(d));
    }
  }
  std::inplace_merge(sample.begin(), sample.begin() + middle, sample.end(),
                     [](const Design& a, const Design& b) { return a.id < b.id; });
  return sample;
}

}  // namespace

void StreamEvaluations(StudyFolder* f, const CaseReader& reader, const ReportOptions& options) {
  const std::int64_t last = reader.LastId();
  const size_t cap = static_cast<size_t>(std::max(options.cloud_cases, 1));
  const bool sampled = last > static_cast<std::int64_t>(cap);
  const std::uint64_t threshold =
      sampled ? SampleThreshold(last, cap) : std::numeric_limits<std::uint64_t>::max();
  KeptDesigns kept(*f, options);
  TwinMatcher twins(&f->result_cases);
  f->all.clear();
  f->tally = EvaluationTally{};
  // Ids are 1, 2, ... (a case is never deleted): read a chunk of them at a time.
  constexpr std::int64_t kChunk = 4096;
  std::vector<std::int64_t> ids;
  for (std::int64_t first = 1; first <= last; first += kChunk) {
    ids.clear();
    for (std::int64_t id = first; id <= std::min(last, first + kChunk - 1); ++id) ids.push_back(id);
    for (auto& c : reader.CasesWithIds(ids)) {
      Design d = FromRecord(std::move(c), f->constraint_tolerance);
      const bool had_first_metrics = !f->tally.first_metrics.empty();
      f->tally.Add(d);
      twins.Match(d);
      if (!sampled) {
        f->all.push_back(std::move(d));
        continue;
      }
      // The first design with metrics names the fallback key metrics: no
      // design before it has any.
      if (!had_first_metrics) {
        for (const auto& m : f->tally.first_metrics) kept.AddMetric(m);
      }
      kept.Offer(d);
      if (SampleKey(d.id) <= threshold) f->all.push_back(std::move(d));
    }
  }
  f->cloud = CloudSample{};
  if (!sampled) return;
  f->cloud.sampled = true;
  f->cloud.sample = f->all.size();
  f->cloud.improvements = kept.improvements();
  f->cloud.front_searched = kept.front_searched();
  f->all = Merge(std::move(f->all), kept.Take());
}

}  // namespace railopt::runner::report
