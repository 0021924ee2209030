#include <railopt/optim/pareto.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <utility>

#include <railopt/core/error.h>

namespace railopt::optim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr EnumName<ParetoTermination> kParetoTerminationNames[] = {
    {ParetoTermination::kBudgetExhausted, "budget-exhausted"},
    {ParetoTermination::kCompleted, "completed"},
    {ParetoTermination::kStopped, "stopped"},
    {ParetoTermination::kNoFeasiblePoint, "no-feasible-point"}};

// An evaluation that can take part in objective comparisons: it did not fail and
// every objective is a number. A model that reports ok with a NaN objective is
// treated like a failed evaluation rather than poisoning the sort.
bool Usable(const FitnessResult& r) {
  if (!r.ok()) return false;
  for (double f : r.objectives) {
    if (!std::isfinite(f)) return false;
  }
  return true;
}

bool IsFeasible(const FitnessResult& r, double tolerance) {
  return Usable(r) && TotalViolation(r, tolerance) == 0.0;
}

bool LexLess(const std::vector<double>& a, const std::vector<double>& b) {
  return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end());
}

// Area dominated by 2-D points sorted by (f1, f2) ascending, every point strictly
// below the reference: each point adds the strip between its f2 and the lowest
// f2 seen so far, from its f1 to the reference.
double SweepArea(const std::vector<std::pair<double, double>>& sorted, double r1, double r2) {
  double area = 0.0;
  double lowest = r2;
  for (const auto& [f1, f2] : sorted) {
    if (f2 < lowest) {
      area += (r1 - f1) * (lowest - f2);
      lowest = f2;
    }
  }
  return area;
}

}  // namespace

bool Dominates(const std::vector<double>& a, const std::vector<double>& b) {
  RAILOPT_CHECK(a.size() == b.size(), "objective vectors of different sizes");
  bool strictly = false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] > b[i]) return false;
    if (a[i] < b[i]) strictly = true;
  }
  return strictly;
}

double TotalViolation(const FitnessResult& r, double tolerance) {
  if (!r.ok()) return kInf;
  double total = 0.0;
  for (double g : r.constraints) {
    if (!(g <= tolerance)) total += std::isnan(g) ? kInf : g;
  }
  for (double h : r.equalities) {
    if (!(std::fabs(h) <= tolerance)) total += std::isnan(h) ? kInf : std::fabs(h);
  }
  return total;
}

bool ConstrainedDominates(const FitnessResult& a, const FitnessResult& b, double tolerance) {
  const bool ua = Usable(a), ub = Usable(b);
  if (!ua) return false;  // a failed point dominates nothing
  if (!ub) return true;   // every usable point dominates a failed one
  const double va = TotalViolation(a, tolerance), vb = TotalViolation(b, tolerance);
  if (va == 0.0 && vb == 0.0) return Dominates(a.objectives, b.objectives);
  return va < vb;  // feasible (0) beats infeasible; lower violation beats higher
}

std::vector<std::vector<size_t>> NonDominatedSort(
    const std::vector<std::vector<double>>& objectives) {
  // Deb's fast non-dominated sort: for each point, the set it dominates and the
  // count of points dominating it; peel off the points whose count reaches 0.
  const size_t n = objectives.size();
  std::vector<std::vector<size_t>> dominated(n);
  std::vector<size_t> count(n, 0);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      if (Dominates(objectives[i], objectives[j])) {
        dominated[i].push_back(j);
        ++count[j];
      } else if (Dominates(objectives[j], objectives[i])) {
        dominated[j].push_back(i);
        ++count[i];
      }
    }
  }
  std::vector<std::vector<size_t>> fronts;
  std::vector<size_t> current;
  for (size_t i = 0; i < n; ++i) {
    if (count[i] == 0) current.push_back(i);
  }
  while (!current.empty()) {
    std::vector<size_t> next;
    for (size_t i : current) {
      for (size_t j : dominated[i]) {
        if (--count[j] == 0) next.push_back(j);
      }
    }
    std::sort(next.begin(), next.end());
    fronts.push_back(std::move(current));
    current = std::move(next);
  }
  return fronts;
}

std::vector<std::vector<size_t>> NonDominatedSort(const std::vector<FitnessResult>& results,
                                                  double tolerance) {
  std::vector<size_t> feasible, infeasible, failed;
  for (size_t i = 0; i < results.size(); ++i) {
    if (!Usable(results[i])) {
      failed.push_back(i);
    } else if (TotalViolation(results[i], tolerance) == 0.0) {
      feasible.push_back(i);
    } else {
      infeasible.push_back(i);
    }
  }
  std::vector<std::vector<size_t>> fronts;
  // Feasible points: Pareto fronts on the objectives.
  if (!feasible.empty()) {
    const size_t m = results[feasible[0]].objectives.size();
    std::vector<std::vector<double>> objectives;
    objectives.reserve(feasible.size());
    for (size_t i : feasible) {
      RAILOPT_CHECK(results[i].objectives.size() == m,
                    "evaluations with different objective counts");
      objectives.push_back(results[i].objectives);
    }
    for (auto& local : NonDominatedSort(objectives)) {
      for (auto& index : local) index = feasible[index];
      std::sort(local.begin(), local.end());
      fronts.push_back(std::move(local));
    }
  }
  // Infeasible points: one front per violation level, lowest first.
  std::vector<double> violation(results.size(), 0.0);
  for (size_t i : infeasible) violation[i] = TotalViolation(results[i], tolerance);
  std::stable_sort(infeasible.begin(), infeasible.end(),
                   [&violation](size_t a, size_t b) { return violation[a] < violation[b]; });
  for (size_t k = 0; k < infeasible.size();) {
    std::vector<size_t> level;
    const double v = violation[infeasible[k]];
    while (k < infeasible.size() && violation[infeasible[k]] == v) level.push_back(infeasible[k++]);
    std::sort(level.begin(), level.end());
    fronts.push_back(std::move(level));
  }
  if (!failed.empty()) fronts.push_back(std::move(failed));
  return fronts;
}

std::vector<double> CrowdingDistance(const std::vector<std::vector<double>>& objectives,
                                     const std::vector<size_t>& front) {
  std::vector<double> distance(front.size(), 0.0);
  if (front.empty()) return distance;
  const size_t m = objectives[front[0]].size();
  for (size_t i : front) {
    RAILOPT_CHECK(objectives[i].size() == m, "front members with different objective counts");
  }
  if (m == 0) return distance;  // failed evaluations: no objectives to spread
  std::vector<size_t> order(front.size());
  for (size_t k = 0; k < m; ++k) {
    std::iota(order.begin(), order.end(), size_t{0});
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      const double fa = objectives[front[a]][k], fb = objectives[front[b]][k];
      return fa < fb || (fa == fb && front[a] < front[b]);
    });
    const double low = objectives[front[order.front()]][k];
    const double high = objectives[front[order.back()]][k];
    distance[order.front()] = kInf;
    distance[order.back()] = kInf;
    if (!(high > low)) continue;  // every member equal in this objective
    for (size_t p = 1; p + 1 < order.size(); ++p) {
      if (distance[order[p]] == kInf) continue;
      distance[order[p]] +=
          (objectives[front[order[p + 1]]][k] - objectives[front[order[p - 1]]][k]) / (high - low);
    }
  }
  return distance;
}

double Hypervolume(const std::vector<std::vector<double>>& points,
                   const std::vector<double>& reference) {
  const size_t m = reference.size();
  if (m == 0 || m > 3) {
    throw UserError("hypervolume is implemented for 1, 2 or 3 objectives, got " +
                    std::to_string(m));
  }
  // Only points strictly inside the reference box contribute.
  std::vector<const std::vector<double>*> inside;
  for (const auto& p : points) {
    RAILOPT_CHECK(p.size() == m, "point and reference point of different sizes");
    bool in = true;
    for (size_t k = 0; k < m; ++k) in = in && p[k] < reference[k];
    if (in) inside.push_back(&p);
  }
  if (inside.empty()) return 0.0;
  if (m == 1) {
    double best = reference[0];
    for (const auto* p : inside) best = std::min(best, (*p)[0]);
    return reference[0] - best;
  }
  if (m == 2) {
    std::vector<std::pair<double, double>> sorted;
    sorted.reserve(inside.size());
    for (const auto* p : inside) sorted.emplace_back((*p)[0], (*p)[1]);
    std::sort(sorted.begin(), sorted.end());
    return SweepArea(sorted, reference[0], reference[1]);
  }
  // 3 objectives (HSO-style slicing): between consecutive f3 values the cross
  // section is the 2-D region dominated by the points with smaller f3.
  std::sort(
      inside.begin(), inside.end(),
      [](const std::vector<double>* a, const std::vector<double>* b) { return (*a)[2] < (*b)[2]; });
  std::vector<std::pair<double, double>> slice;  // sorted by (f1, f2)
  slice.reserve(inside.size());
  double volume = 0.0;
  for (size_t i = 0; i < inside.size(); ++i) {
    const std::pair<double, double> q((*inside[i])[0], (*inside[i])[1]);
    slice.insert(std::lower_bound(slice.begin(), slice.end(), q), q);
    const double z = (*inside[i])[2];
    const double next = i + 1 < inside.size() ? (*inside[i + 1])[2] : reference[2];
    if (next > z) volume += SweepArea(slice, reference[0], reference[1]) * (next - z);
  }
  return volume;
}

size_t KneeIndex(const std::vector<std::vector<double>>& objectives) {
  const size_t m = objectives.empty() ? 0 : objectives.front().size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> lo(m, nan), hi(m, nan);
  for (const auto& f : objectives) {
    RAILOPT_CHECK(f.size() == m, "front designs with different objective counts");
    for (size_t k = 0; k < m; ++k) {
      lo[k] = std::isnan(lo[k]) ? f[k] : std::min(lo[k], f[k]);
      hi[k] = std::isnan(hi[k]) ? f[k] : std::max(hi[k], f[k]);
    }
  }
  size_t knee = 0;
  double least = kInf;
  for (size_t i = 0; i < objectives.size(); ++i) {
    double sum = 0.0;
    for (size_t k = 0; k < m; ++k) {
      const double span = hi[k] - lo[k];
      sum += span > 0.0 ? (objectives[i][k] - lo[k]) / span : 0.0;
    }
    if (sum < least) least = sum, knee = i;
  }
  return knee;
}

namespace {

// The points a front is built from: the feasible ones (*feasible), or when
// there is none, the least-violating usable points.
std::vector<size_t> FrontCandidates(const std::vector<FitnessResult>& results, double tolerance,
                                    bool* feasible) {
  std::vector<size_t> candidates;
  for (size_t i = 0; i < results.size(); ++i) {
    if (IsFeasible(results[i], tolerance)) candidates.push_back(i);
  }
  *feasible = !candidates.empty();
  if (*feasible) return candidates;
  double least = kInf;
  for (size_t i = 0; i < results.size(); ++i) {
    if (Usable(results[i])) least = std::min(least, TotalViolation(results[i], tolerance));
  }
  for (size_t i = 0; i < results.size(); ++i) {
    if (Usable(results[i]) && TotalViolation(results[i], tolerance) == least) {
      candidates.push_back(i);
    }
  }
  return candidates;
}

// The non-dominated candidates (sorted lexicographically by their m
// objectives), each objective vector once. A point can only be dominated by
// (or equal to) one before it, so one pass builds the front. With 2 or 3
// objectives, "some earlier point is <= in objectives 2..m" is a query on the
// staircase of the earlier points' (f2, f3): O(N log N). More objectives:
// against every kept point, O(N F).
std::vector<size_t> NondominatedInLexOrder(const std::vector<FitnessResult>& results,
                                           const std::vector<size_t>& candidates, size_t m) {
  std::vector<size_t> kept;
  if (m == 2) {
    double lowest = kInf;  // lowest f2 of the earlier points
    for (size_t i : candidates) {
      const double f2 = results[i].objectives[1];
      if (f2 < lowest) {
        kept.push_back(i);
        lowest = f2;
      }
    }
  } else if (m == 3) {
    // Staircase: f2 -> the lowest f3 among earlier points with that f2 or less;
    // f3 strictly decreases as f2 increases.
    std::map<double, double> stairs;
    for (size_t i : candidates) {
      const double f2 = results[i].objectives[1], f3 = results[i].objectives[2];
      auto at = stairs.upper_bound(f2);
      if (at != stairs.begin() && std::prev(at)->second <= f3) continue;  // dominated or equal
      kept.push_back(i);
      // Entries with f2' >= f2 and f3' >= f3 are now covered by this point.
      auto erase = stairs.lower_bound(f2);
      while (erase != stairs.end() && erase->second >= f3) erase = stairs.erase(erase);
      stairs[f2] = f3;
    }
  } else {
    for (size_t i : candidates) {
      const auto& f = results[i].objectives;
      bool beaten = false;
      for (size_t j : kept) {
        const auto& g = results[j].objectives;
        if (g == f || Dominates(g, f)) {
          beaten = true;
          break;
        }
      }
      if (!beaten) kept.push_back(i);
    }
  }
  return kept;
}

}  // namespace

ParetoFront ParetoFront::FromEvaluations(const std::vector<std::vector<double>>& points,
                                         const std::vector<FitnessResult>& results,
                                         double tolerance) {
  RAILOPT_CHECK(points.size() == results.size(), "points and results of different sizes");
  ParetoFront front;
  std::vector<size_t> candidates = FrontCandidates(results, tolerance, &front.feasible);
  std::sort(candidates.begin(), candidates.end(), [&results](size_t a, size_t b) {
    if (LexLess(results[a].objectives, results[b].objectives)) return true;
    if (LexLess(results[b].objectives, results[a].objectives)) return false;
    return a < b;
  });
  const size_t m = candidates.empty() ? 0 : results[candidates[0]].objectives.size();
  for (size_t i : candidates) {
    RAILOPT_CHECK(results[i].objectives.size() == m, "evaluations with different objective counts");
  }
  for (size_t i : NondominatedInLexOrder(results, candidates, m)) {
    front.points.push_back(points[i]);
    front.objectives.push_back(results[i].objectives);
    front.results.push_back(results[i]);
  }
  return front;
}

const char* ToString(ParetoMethod method) { return EnumToName(kParetoMethodNames, method); }

const char* ToString(ParetoTermination termination) {
  return EnumToName(kParetoTerminationNames, termination);
}

std::string CheckReferencePoint(const std::vector<double>& reference, size_t objectives) {
  if (reference.empty()) return "";
  if (reference.size() != objectives) {
    return "reference_point has " + std::to_string(reference.size()) + " entries for " +
           std::to_string(objectives) + " objectives";
  }
  if (objectives > 3) return "hypervolume is implemented for 1, 2 or 3 objectives";
  for (double r : reference) {
    if (!std::isfinite(r)) return "reference_point entries must be finite numbers";
  }
  return "";
}

void ParetoSummary::SetFront(ParetoFront new_front) {
  front = std::move(new_front);
  if (reference_point.empty()) {
    hypervolume = std::numeric_limits<double>::quiet_NaN();
  } else {
    hypervolume = front.feasible ? Hypervolume(front.objectives, reference_point) : 0.0;
  }
}

std::string ParetoSummary::BriefReport() const {
  std::ostringstream out;
  out << algorithm << ": " << ToString(termination) << " after " << evaluations << " evaluations ("
      << failed_evaluations << " failed";
  if (repeated_evaluations > 0)
    out << ", " << repeated_evaluations << " repeated designs not computed again";
  out << ") in " << wall_time_s << " s; front of " << front.size()
      << (front.feasible ? " feasible" : " infeasible") << " designs";
  if (!reference_point.empty()) {
    out << ", hypervolume " << hypervolume << " (reference";
    for (double r : reference_point) out << " " << r;
    out << ")";
  }
  return out.str();
}

std::string ParetoSummary::FullReport() const {
  std::ostringstream out;
  out << BriefReport() << "\n" << message << "\n";
  for (size_t i = 0; i < front.size(); ++i) {
    out << "  design " << i << ": f =";
    for (double f : front.objectives[i]) out << " " << f;
    out << "; x =";
    for (double x : front.points[i]) out << " " << x;
    out << "\n";
  }
  return out.str();
}

}  // namespace railopt::optim
