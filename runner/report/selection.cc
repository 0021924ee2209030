#include <railopt/runner/report/selection.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include <railopt/optim/pareto.h>

namespace railopt::runner::report {
namespace {

// Indices (into f.all) of the non-dominated feasible designs on the goals, in
// the order of the first goal.
std::vector<size_t> NonDominated(const StudyFolder& f) {
  std::vector<size_t> candidates;
  std::vector<optim::FitnessResult> results;
  for (size_t i = 0; i < f.all.size(); ++i) {
    const Design& d = f.all[i];
    if (!d.ok || !d.feasible) continue;
    optim::FitnessResult r;
    bool finite = true;
    for (const auto& g : f.goals) {
      r.objectives.push_back(g.Of(d));
      finite = finite && std::isfinite(r.objectives.back());
    }
    if (!finite) continue;
    candidates.push_back(i);
    results.push_back(std::move(r));
  }
  const std::vector<std::vector<double>> no_points(results.size());
  const optim::ParetoFront pareto = optim::ParetoFront::FromEvaluations(no_points, results, 0.0);
  // ParetoFront keeps one design per objective vector; the designs that share
  // a front member's objectives are on the front too.
  const std::set<std::vector<double>> on_front(pareto.objectives.begin(), pareto.objectives.end());
  std::vector<size_t> front;
  for (size_t k = 0; k < candidates.size(); ++k) {
    if (on_front.count(results[k].objectives) > 0) front.push_back(candidates[k]);
  }
  const Goal& first = f.goals.front();
  std::sort(front.begin(), front.end(),
            [&](size_t a, size_t b) { return first.Of(f.all[a]) < first.Of(f.all[b]); });
  return front;
}

// The chosen designs in the order chosen: a design chosen again (same inputs)
// takes one more role instead of a second row.
class ChosenList {
 public:
  explicit ChosenList(int max_chosen) : max_chosen_(max_chosen) {}
  void Add(const Design& d, const std::string& role) {
    for (auto& c : chosen_) {
      if (SameInputs(c.design, d) && !d.inputs.empty()) {
        c.role += ", " + role;
        return;
      }
    }
    if (static_cast<int>(chosen_.size()) < max_chosen_) chosen_.push_back({d, role, {}, false});
  }
  bool empty() const { return chosen_.empty(); }
  std::vector<Chosen> Take() { return std::move(chosen_); }

 private:
  int max_chosen_;
  std::vector<Chosen> chosen_;
};

}  // namespace

std::vector<Design> FrontDesigns(const StudyFolder& f) {
  std::vector<Design> front;
  for (const auto& c : f.result_cases) {
    if (c.name.rfind("front", 0) == 0) front.push_back(c);
  }
  if (front.empty() && f.goals.size() >= 2) {
    for (size_t i : NonDominated(f)) front.push_back(f.all[i]);
  }
  const Goal& first = f.goals.front();
  std::stable_sort(front.begin(), front.end(),
                   [&](const Design& a, const Design& b) { return first.Of(a) < first.Of(b); });
  return front;
}

size_t KneeIndex(const std::vector<Design>& front, const std::vector<Goal>& goals) {
  std::vector<std::vector<double>> objectives;
  for (const auto& d : front) {
    std::vector<double>& f = objectives.emplace_back();
    for (const auto& g : goals) f.push_back(g.Of(d));
  }
  return optim::KneeIndex(objectives);
}

std::vector<Chosen> ChooseOnFront(const StudyFolder& f, const std::vector<Design>& front,
                                  int max_chosen) {
  ChosenList chosen(max_chosen);
  if (front.empty()) return chosen.Take();
  for (const auto& g : f.goals) {
    const auto it =
        std::min_element(front.begin(), front.end(),
                         [&](const Design& a, const Design& b) { return g.Of(a) < g.Of(b); });
    chosen.Add(*it, "min " + ShortLabel(g.name));
  }
  if (front.size() >= 3) chosen.Add(front[KneeIndex(front, f.goals)], "knee");
  // The weighted objective's optimum, where it lands on the front.
  for (const auto& c : f.result_cases) {
    if (c.name == "weighted") chosen.Add(c, "weighted optimum");
  }
  return chosen.Take();
}

std::vector<Chosen> ChooseOptimum(const StudyFolder& f, int max_chosen) {
  ChosenList chosen(max_chosen);
  for (const auto& c : f.result_cases) {
    if (c.name == "best") chosen.Add(c, "best");
  }
  if (chosen.empty()) {
    const Design* best = nullptr;
    for (const auto& d : f.all) {
      if (d.ok && d.feasible && std::isfinite(d.objective) &&
          (best == nullptr || d.objective < best->objective)) {
        best = &d;
      }
    }
    if (best) chosen.Add(*best, "best feasible recorded");
  }
  return chosen.Take();
}

std::vector<Chosen> ChooseSweepMinima(const StudyFolder& f, int max_chosen) {
  ChosenList chosen(max_chosen);
  if (f.key_metrics.empty()) return chosen.Take();
  // No objective in a sweep: the lowest value of the first key metric and of
  // the first key metric in another unit (ride against stroke or power), so
  // that the chosen designs show a trade-off rather than one corner twice.
  std::vector<std::string> metrics = {f.key_metrics.front()};
  const std::string first_unit = SplitUnit(f.key_metrics.front()).unit;
  for (const auto& m : f.key_metrics) {
    if (SplitUnit(m).unit != first_unit) {
      metrics.push_back(m);
      break;
    }
  }
  for (const auto& m : metrics) {
    const Design* best = nullptr;
    for (const auto& d : f.all) {
      if (d.ok && std::isfinite(d.Metric(m)) &&
          (best == nullptr || d.Metric(m) < best->Metric(m))) {
        best = &d;
      }
    }
    if (best) chosen.Add(*best, "min " + ShortLabel(m));
  }
  return chosen.Take();
}

std::vector<Chosen> ChooseResultCases(const StudyFolder& f, int max_chosen) {
  ChosenList chosen(max_chosen);
  for (const auto& c : f.result_cases) chosen.Add(c, c.name);
  return chosen.Take();
}

}  // namespace railopt::runner::report
