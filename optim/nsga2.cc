#include "optim/nsga2.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "core/error.h"
#include "optim/batch_evaluator.h"
#include "optim/design_space.h"

namespace railopt::optim {
namespace {

// splitmix64's finalizer: spreads (seed, generation) over the whole 64-bit
// seed space so that neighbouring generations get unrelated streams.
std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t GenerationSeed(std::uint64_t seed, int generation) {
  return Mix(Mix(seed + 0x9E3779B97F4A7C15ULL) + static_cast<std::uint64_t>(generation));
}

// The per-generation random stream: 53 random bits -> [0, 1), independent of
// the standard library's distributions (same as design_space.cc).
class Random {
 public:
  explicit Random(std::uint64_t seed) : generator_(seed) {}
  double Unit() { return static_cast<double>(generator_() >> 11) * (1.0 / 9007199254740992.0); }
  // Uniform integer in [0, n).
  size_t Below(size_t n) {
    return std::min(n - 1, static_cast<size_t>(Unit() * static_cast<double>(n)));
  }
  std::vector<size_t> Permutation(size_t n) {
    std::vector<size_t> p(n);
    std::iota(p.begin(), p.end(), size_t{0});
    for (size_t i = n; i > 1; --i) std::swap(p[i - 1], p[Below(i)]);  // Fisher-Yates
    return p;
  }

 private:
  std::mt19937_64 generator_;
};

// Population member: a unit-box point, its evaluation, and its non-domination
// rank and crowding distance within the set it was last sorted in.
struct Individual {
  std::vector<double> u;
  FitnessResult fitness;
  size_t rank = 0;
  double crowding = 0.0;
};

// Sorts `pool` into fronts, sets every member's rank and crowding distance (per
// front of the pool, Deb 2002 sec. III-C), and keeps the best `keep`: whole
// fronts while they fit, then the last front's members of largest crowding
// distance (ties by index, so the choice is deterministic).
std::vector<Individual> Survive(std::vector<Individual> pool, size_t keep, double tolerance) {
  std::vector<FitnessResult> results;
  std::vector<std::vector<double>> objectives;
  results.reserve(pool.size());
  objectives.reserve(pool.size());
  for (const auto& member : pool) {
    results.push_back(member.fitness);
    // Failed (or non-finite) evaluations carry no objectives: crowding 0.
    bool usable = member.fitness.ok;
    for (double f : member.fitness.objectives) usable = usable && std::isfinite(f);
    objectives.push_back(usable ? member.fitness.objectives : std::vector<double>{});
  }
  const auto fronts = NonDominatedSort(results, tolerance);
  std::vector<Individual> next;
  next.reserve(keep);
  for (size_t r = 0; r < fronts.size() && next.size() < keep; ++r) {
    const auto& front = fronts[r];
    // Infeasible members of one violation level have objectives too, but their
    // crowding only breaks ties among equally infeasible points.
    const auto distance = CrowdingDistance(objectives, front);
    for (size_t k = 0; k < front.size(); ++k) {
      pool[front[k]].rank = r;
      pool[front[k]].crowding = distance[k];
    }
    if (next.size() + front.size() <= keep) {
      for (size_t i : front) next.push_back(pool[i]);
      continue;
    }
    std::vector<size_t> order(front.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return distance[a] > distance[b] || (distance[a] == distance[b] && front[a] < front[b]);
    });
    for (size_t k = 0; next.size() < keep; ++k) next.push_back(pool[front[order[k]]]);
  }
  return next;
}

// Crowded-comparison binary tournament (Deb 2002 sec. III-C): lower rank wins,
// then larger crowding distance, then a fair coin.
size_t Tournament(const std::vector<Individual>& population, size_t a, size_t b, Random& random) {
  const Individual& x = population[a];
  const Individual& y = population[b];
  if (x.rank != y.rank) return x.rank < y.rank ? a : b;
  if (x.crowding != y.crowding) return x.crowding > y.crowding ? a : b;
  return random.Unit() < 0.5 ? a : b;
}

// SBX's spread factor for one side (Deb & Agrawal 1995, bounded form of Deb's
// NSGA-II reference code): beta from the distance to the bound, then the
// inverse of the bounded polynomial distribution at the draw r.
double SpreadFactor(double beta, double eta, double r) {
  const double alpha = 2.0 - std::pow(beta, -(eta + 1.0));
  if (r <= 1.0 / alpha) return std::pow(r * alpha, 1.0 / (eta + 1.0));
  return std::pow(1.0 / (2.0 - r * alpha), 1.0 / (eta + 1.0));
}

// Simulated binary crossover in [0, 1]^n: each variable is recombined with
// probability 1/2 when the parents differ in it.
void Crossover(const std::vector<double>& p1, const std::vector<double>& p2, double probability,
               double eta, Random& random, std::vector<double>* c1, std::vector<double>* c2) {
  *c1 = p1;
  *c2 = p2;
  if (random.Unit() > probability) return;
  for (size_t i = 0; i < p1.size(); ++i) {
    if (random.Unit() > 0.5) continue;
    if (std::fabs(p1[i] - p2[i]) <= 1.0e-14) continue;
    const double y1 = std::min(p1[i], p2[i]);
    const double y2 = std::max(p1[i], p2[i]);
    const double r = random.Unit();
    const double q1 = SpreadFactor(1.0 + 2.0 * y1 / (y2 - y1), eta, r);
    const double q2 = SpreadFactor(1.0 + 2.0 * (1.0 - y2) / (y2 - y1), eta, r);
    const double a = std::clamp(0.5 * ((y1 + y2) - q1 * (y2 - y1)), 0.0, 1.0);
    const double b = std::clamp(0.5 * ((y1 + y2) + q2 * (y2 - y1)), 0.0, 1.0);
    if (random.Unit() <= 0.5) {
      (*c1)[i] = b;
      (*c2)[i] = a;
    } else {
      (*c1)[i] = a;
      (*c2)[i] = b;
    }
  }
}

// Polynomial mutation in [0, 1]^n (Deb & Goyal 1996, bounded form of Deb's
// reference code): the perturbation shrinks near the bound it points to.
void Mutate(std::vector<double>* u, double probability, double eta, Random& random) {
  const double power = 1.0 / (eta + 1.0);
  for (double& y : *u) {
    if (random.Unit() > probability) continue;
    const double r = random.Unit();
    double delta = 0.0;
    if (r <= 0.5) {
      const double value = 2.0 * r + (1.0 - 2.0 * r) * std::pow(1.0 - y, eta + 1.0);
      delta = std::pow(value, power) - 1.0;
    } else {
      const double value = 2.0 * (1.0 - r) + 2.0 * (r - 0.5) * std::pow(y, eta + 1.0);
      delta = 1.0 - std::pow(value, power);
    }
    y = std::clamp(y + delta, 0.0, 1.0);
  }
}

// Offspring of one generation (Deb's mating scheme): two random permutations of
// the parents; each consecutive four give two tournaments, whose winners make
// two children. Every parent enters exactly two tournaments.
std::vector<std::vector<double>> Offspring(const std::vector<Individual>& parents,
                                           const Nsga2Options& options, double mutation,
                                           Random& random) {
  const size_t n = parents.size();
  std::vector<std::vector<double>> children;
  children.reserve(n);
  std::vector<double> c1, c2;
  for (int pass = 0; pass < 2; ++pass) {
    const auto order = random.Permutation(n);
    for (size_t i = 0; i + 3 < n; i += 4) {
      const size_t a = Tournament(parents, order[i], order[i + 1], random);
      const size_t b = Tournament(parents, order[i + 2], order[i + 3], random);
      Crossover(parents[a].u, parents[b].u, options.crossover_probability, options.crossover_eta,
                random, &c1, &c2);
      Mutate(&c1, mutation, options.mutation_eta, random);
      Mutate(&c2, mutation, options.mutation_eta, random);
      children.push_back(c1);
      children.push_back(c2);
    }
  }
  return children;
}

}  // namespace

bool Nsga2Options::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (population < 8 || population % 4 != 0) {
    return fail("population must be a multiple of 4 and >= 8, got " + std::to_string(population));
  }
  if (max_evaluations < population) {
    return fail("max_evaluations (" + std::to_string(max_evaluations) +
                ") must be at least one population (" + std::to_string(population) + ")");
  }
  if (!(crossover_probability >= 0.0 && crossover_probability <= 1.0)) {
    return fail("crossover_probability must be in [0, 1]");
  }
  if (!(mutation_probability >= 0.0 && mutation_probability <= 1.0)) {
    return fail("mutation_probability must be in [0, 1] (0: 1/dimension)");
  }
  if (!(crossover_eta >= 1.0 && crossover_eta <= 100.0)) {
    return fail("crossover_eta must be in [1, 100]");
  }
  if (!(mutation_eta >= 1.0 && mutation_eta <= 100.0)) {
    return fail("mutation_eta must be in [1, 100]");
  }
  if (!(constraint_tolerance >= 0.0)) return fail("constraint_tolerance must be >= 0");
  for (double r : reference_point) {
    if (!std::isfinite(r)) return fail("reference_point entries must be finite numbers");
  }
  return true;
}

Nsga2::Nsga2(const Problem& problem, Nsga2Options options, EvaluationRecord record)
    : problem_(problem), options_(std::move(options)), record_(std::move(record)) {
  std::string error;
  if (!options_.IsValid(&error)) throw UserError(SourceLocation{}, "optimizer", error);
  if (problem_.objective_count() < 2) {
    throw UserError(SourceLocation{}, "objectives",
                    "NSGA-II needs at least 2 objectives, the problem has " +
                        std::to_string(problem_.objective_count()));
  }
  error = CheckReferencePoint(options_.reference_point, problem_.objective_count());
  if (!error.empty()) throw UserError(SourceLocation{}, "reference_point", error);
  if (record_.points.size() != record_.results.size()) {
    throw UserError("resume record: " + std::to_string(record_.points.size()) + " points but " +
                    std::to_string(record_.results.size()) + " results");
  }
  for (size_t k = 0; k < record_.results.size(); ++k) {
    const FitnessResult& r = record_.results[k];
    if (r.ok && r.objectives.size() != problem_.objective_count()) {
      throw UserError("resume record: evaluation " + std::to_string(k) + " has " +
                      std::to_string(r.objectives.size()) + " objectives, the study has " +
                      std::to_string(problem_.objective_count()));
    }
  }
}

ParetoSummary Nsga2::Run() {
  const auto start_time = std::chrono::steady_clock::now();
  const size_t n = problem_.dimension();
  const size_t m = problem_.objective_count();
  const auto lower = problem_.lower_bounds();
  const auto upper = problem_.upper_bounds();
  RAILOPT_CHECK(lower.size() == n && upper.size() == n, "bounds of the wrong size");
  const size_t population = static_cast<size_t>(options_.population);
  const int generations = options_.max_evaluations / options_.population;
  const double mutation = options_.mutation_probability > 0.0
                              ? options_.mutation_probability
                              : 1.0 / static_cast<double>(std::max<size_t>(n, 1));
  const BatchEvaluator evaluator(problem_, options_.threads);

  auto to_problem = [&](const std::vector<double>& u) {
    std::vector<double> x(n);
    for (size_t i = 0; i < n; ++i) x[i] = lower[i] + u[i] * (upper[i] - lower[i]);
    return x;
  };

  ParetoSummary summary;
  summary.algorithm = "nsga2";
  summary.reference_point = options_.reference_point;
  std::vector<std::vector<double>> archive_points;
  std::vector<FitnessResult> archive_results;
  size_t next_index = 0;  // global index of the next evaluation

  // A design's exact bits (problem coordinates): what reuse_repeated_designs
  // compares.
  auto key_of = [](const std::vector<double>& x) {
    return std::string(reinterpret_cast<const char*>(x.data()), x.size() * sizeof(double));
  };

  // Evaluates one generation's points: evaluations already in the record are
  // taken from it (after checking that the record made the same point), a
  // child that repeats one of `parents` (or an earlier child of this batch)
  // from that result, the rest are computed as one batch.
  auto evaluate = [&](const std::vector<std::vector<double>>& units,
                      const std::vector<Individual>& parents) {
    std::vector<std::vector<double>> xs;
    xs.reserve(units.size());
    for (const auto& u : units) xs.push_back(to_problem(u));
    std::vector<FitnessResult> results(units.size());
    std::vector<size_t> fresh_slots;                      // not from the record
    std::vector<size_t> computed_slots;                   // of those: computed, not repeats
    std::vector<std::pair<size_t, size_t>> repeats;       // (slot, slot it repeats)
    std::unordered_map<std::string, size_t> batch_first;  // key -> first fresh slot
    // A child repeats a design when crossover and mutation both left a parent
    // as it was, so the parents' designs are the ones to look in.
    std::unordered_map<std::string, const FitnessResult*> parent_result;
    if (options_.reuse_repeated_designs) {
      parent_result.reserve(parents.size());
      batch_first.reserve(units.size());
      for (const Individual& parent : parents)
        parent_result.emplace(key_of(to_problem(parent.u)), &parent.fitness);
    }
    for (size_t j = 0; j < units.size(); ++j) {
      const size_t k = next_index + j;
      if (k < record_.points.size()) {
        const auto& recorded = record_.points[k];
        bool same = recorded.size() == n;
        for (size_t i = 0; same && i < n; ++i) {
          // Exact in binary; a decimal round trip with 17 digits is exact too,
          // so a relative 1e-12 of the range only absorbs a lossy recorder.
          same = std::fabs(recorded[i] - xs[j][i]) <= 1.0e-12 * std::fabs(upper[i] - lower[i]);
        }
        if (!same) {
          throw UserError("resume record does not match this study at evaluation " +
                          std::to_string(k) +
                          ": the recorded design differs from the one this run makes (was the "
                          "study file, seed or optimizer changed?)");
        }
        results[j] = record_.results[k];
        ++summary.reused_evaluations;
      } else {
        fresh_slots.push_back(j);
        if (options_.reuse_repeated_designs) {
          std::string key = key_of(xs[j]);
          if (const auto it = parent_result.find(key); it != parent_result.end()) {
            results[j] = *it->second;
            ++summary.repeated_evaluations;
            continue;
          }
          if (const auto [it, inserted] = batch_first.emplace(std::move(key), j); !inserted) {
            repeats.emplace_back(j, it->second);
            ++summary.repeated_evaluations;
            continue;
          }
        }
        computed_slots.push_back(j);
      }
    }
    if (!fresh_slots.empty()) {
      std::vector<std::vector<double>> points;
      points.reserve(computed_slots.size());
      for (size_t slot : computed_slots) points.push_back(xs[slot]);
      auto computed = evaluator.Evaluate(points);
      for (size_t f = 0; f < computed.size(); ++f) {
        if (computed[f].ok) {
          RAILOPT_CHECK(computed[f].objectives.size() == m,
                        "a multi-objective problem must fill objective_count() objectives");
        }
        results[computed_slots[f]] = std::move(computed[f]);
      }
      for (const auto& [slot, first] : repeats) results[slot] = results[first];
      // The callback sees every evaluation not taken from the record, repeats
      // included, in evaluation order: as without reuse.
      if (callback_) {
        std::vector<std::vector<double>> given_points;
        std::vector<FitnessResult> given;
        for (size_t slot : fresh_slots) {
          given_points.push_back(xs[slot]);
          given.push_back(results[slot]);
        }
        callback_(given_points, given);
      }
    }
    next_index += units.size();
    summary.evaluations += static_cast<int>(units.size());
    for (const auto& r : results) summary.failed_evaluations += r.ok ? 0 : 1;
    if (options_.archive) {
      archive_points.insert(archive_points.end(), xs.begin(), xs.end());
      archive_results.insert(archive_results.end(), results.begin(), results.end());
    }
    return results;
  };

  // Generation 0: a Latin hypercube of the box (even coverage of every variable).
  std::vector<Individual> parents;
  {
    auto units = LatinHypercube(population, n, GenerationSeed(options_.seed, 0));
    auto results = evaluate(units, {});
    std::vector<Individual> pool(population);
    for (size_t i = 0; i < population; ++i) {
      pool[i].u = std::move(units[i]);
      pool[i].fitness = std::move(results[i]);
    }
    parents = Survive(std::move(pool), population, options_.constraint_tolerance);
  }
  summary.generations = 1;
  bool stopped = false;
  for (int g = 1; g < generations; ++g) {
    if (stop_ && stop_()) {
      stopped = true;
      break;
    }
    Random random(GenerationSeed(options_.seed, g));
    auto units = Offspring(parents, options_, mutation, random);
    auto results = evaluate(units, parents);
    std::vector<Individual> pool = std::move(parents);
    pool.reserve(2 * population);
    for (size_t i = 0; i < units.size(); ++i) {
      Individual child;
      child.u = std::move(units[i]);
      child.fitness = std::move(results[i]);
      pool.push_back(std::move(child));
    }
    parents = Survive(std::move(pool), population, options_.constraint_tolerance);
    ++summary.generations;
  }

  if (options_.archive) {
    summary.SetFront(ParetoFront::FromEvaluations(archive_points, archive_results,
                                                  options_.constraint_tolerance));
  } else {
    std::vector<std::vector<double>> xs;
    std::vector<FitnessResult> results;
    for (const auto& member : parents) {
      xs.push_back(to_problem(member.u));
      results.push_back(member.fitness);
    }
    summary.SetFront(ParetoFront::FromEvaluations(xs, results, options_.constraint_tolerance));
  }
  std::ostringstream message;
  if (!summary.front.feasible) {
    summary.termination = ParetoTermination::kNoFeasiblePoint;
    message << (summary.front.empty() ? "every evaluation failed"
                                      : "no evaluated design satisfies the constraints");
  } else if (stopped) {
    summary.termination = ParetoTermination::kStopped;
    message << "stopped on request";
  } else {
    summary.termination = ParetoTermination::kBudgetExhausted;
    message << "evaluation budget spent";
  }
  message << " after " << summary.generations << " of " << generations << " generations of "
          << population;
  if (record_.points.size() > static_cast<size_t>(summary.evaluations)) {
    message << "; the record held "
            << record_.points.size() - static_cast<size_t>(summary.evaluations)
            << " evaluations beyond this run's budget (unused)";
  }
  summary.message = message.str();
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return summary;
}

ParetoSummary MinimizeNsga2(const Problem& problem, const Nsga2Options& options) {
  return Nsga2(problem, options).Run();
}

}  // namespace railopt::optim
