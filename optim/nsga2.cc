#include <railopt/optim/nsga2.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <unordered_map>
#include <utility>

#include <railopt/core/error.h>
#include <railopt/optim/batch_evaluator.h>
#include <railopt/optim/design_space.h>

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
    bool usable = member.fitness.ok();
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

// `pool` with the evaluated points of a batch appended (points skipped on a
// stop request are left out).
std::vector<Individual> Join(std::vector<Individual> pool, std::vector<std::vector<double>> units,
                             std::vector<FitnessResult> results) {
  pool.reserve(pool.size() + units.size());
  for (size_t i = 0; i < units.size(); ++i) {
    if (!results[i].evaluated()) continue;
    Individual member;
    member.u = std::move(units[i]);
    member.fitness = std::move(results[i]);
    pool.push_back(std::move(member));
  }
  return pool;
}

// A design's exact bits (problem coordinates): what reuse_repeated_designs
// compares.
std::string KeyOf(const std::vector<double>& x) {
  return std::string(reinterpret_cast<const char*>(x.data()), x.size() * sizeof(double));
}

// Evaluates the generations of one run as batches, answers repeated designs
// from their first evaluation, counts evaluations into the summary and keeps
// the archive of every evaluation (Nsga2Options::archive).
class GenerationEvaluator {
 public:
  GenerationEvaluator(const Problem& problem, const Nsga2Options& options, ParetoSummary* summary)
      : options_(options),
        evaluator_(problem, options.threads),
        lower_(problem.lower_bounds()),
        upper_(problem.upper_bounds()),
        objectives_(problem.objective_count()),
        summary_(summary) {
    RAILOPT_CHECK(lower_.size() == problem.dimension() && upper_.size() == problem.dimension(),
                  "bounds of the wrong size");
  }

  std::vector<double> ToProblem(const std::vector<double>& u) const {
    std::vector<double> x(u.size());
    for (size_t i = 0; i < u.size(); ++i) x[i] = lower_[i] + u[i] * (upper_[i] - lower_[i]);
    return x;
  }

  // One generation's points (unit box), in order. A child that repeats one of
  // `parents` (or an earlier child of this batch) takes that result; the rest
  // are computed as one batch. Points skipped on a stop request come back with
  // evaluated() false and are not counted.
  std::vector<FitnessResult> Evaluate(const std::vector<std::vector<double>>& units,
                                      const std::vector<Individual>& parents);

  ParetoFront ArchiveFront() const {
    return ParetoFront::FromEvaluations(archive_points_, archive_results_,
                                        options_.constraint_tolerance);
  }
  ParetoFront FrontOf(const std::vector<Individual>& members) const {
    std::vector<std::vector<double>> xs;
    std::vector<FitnessResult> results;
    for (const auto& member : members) {
      xs.push_back(ToProblem(member.u));
      results.push_back(member.fitness);
    }
    return ParetoFront::FromEvaluations(xs, results, options_.constraint_tolerance);
  }

 private:
  const Nsga2Options& options_;
  const BatchEvaluator evaluator_;
  std::vector<double> lower_, upper_;
  size_t objectives_;
  ParetoSummary* summary_;
  std::vector<std::vector<double>> archive_points_;
  std::vector<FitnessResult> archive_results_;
};

std::vector<FitnessResult> GenerationEvaluator::Evaluate(
    const std::vector<std::vector<double>>& units, const std::vector<Individual>& parents) {
  std::vector<std::vector<double>> xs;
  xs.reserve(units.size());
  for (const auto& u : units) xs.push_back(ToProblem(u));
  std::vector<FitnessResult> results(units.size());
  std::vector<size_t> computed_slots;                   // not repeats
  std::vector<std::pair<size_t, size_t>> repeats;       // (slot, slot it repeats)
  std::unordered_map<std::string, size_t> batch_first;  // key -> first slot
  // A child repeats a design when crossover and mutation both left a parent
  // as it was, so the parents' designs are the ones to look in.
  std::unordered_map<std::string, const FitnessResult*> parent_result;
  if (options_.reuse_repeated_designs) {
    parent_result.reserve(parents.size());
    batch_first.reserve(units.size());
    for (const Individual& parent : parents)
      parent_result.emplace(KeyOf(ToProblem(parent.u)), &parent.fitness);
  }
  for (size_t j = 0; j < units.size(); ++j) {
    if (options_.reuse_repeated_designs) {
      std::string key = KeyOf(xs[j]);
      if (const auto it = parent_result.find(key); it != parent_result.end()) {
        results[j] = *it->second;
        ++summary_->repeated_evaluations;
        continue;
      }
      if (const auto [it, inserted] = batch_first.emplace(std::move(key), j); !inserted) {
        repeats.emplace_back(j, it->second);
        continue;
      }
    }
    computed_slots.push_back(j);
  }
  std::vector<std::vector<double>> points;
  points.reserve(computed_slots.size());
  for (size_t slot : computed_slots) points.push_back(xs[slot]);
  auto computed = evaluator_.Evaluate(points);
  for (size_t f = 0; f < computed.size(); ++f) {
    if (computed[f].ok()) {
      RAILOPT_CHECK(computed[f].objectives.size() == objectives_,
                    "a multi-objective problem must fill objective_count() objectives");
    }
    results[computed_slots[f]] = std::move(computed[f]);
  }
  for (const auto& [slot, first] : repeats) {
    results[slot] = results[first];
    if (results[slot].evaluated()) ++summary_->repeated_evaluations;
  }
  for (size_t j = 0; j < results.size(); ++j) {
    if (!results[j].evaluated()) continue;
    ++summary_->evaluations;
    if (!results[j].ok()) ++summary_->failed_evaluations;
    if (options_.archive) {
      archive_points_.push_back(xs[j]);
      archive_results_.push_back(results[j]);
    }
  }
  return results;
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
  if (initial_points.size() > static_cast<size_t>(population)) {
    return fail("more initial points than one population");
  }
  for (const auto& point : initial_points) {
    for (double u : point) {
      if (!(u >= 0.0 && u <= 1.0)) return fail("initial points must lie in the unit box");
    }
  }
  return true;
}

Nsga2::Nsga2(const Problem& problem, Nsga2Options options)
    : problem_(problem), options_(std::move(options)) {
  std::string error;
  if (!options_.IsValid(&error)) throw UserError(SourceLocation{}, "optimizer", error);
  if (problem_.objective_count() < 2) {
    throw UserError(SourceLocation{}, "objectives",
                    "NSGA-II needs at least 2 objectives, the problem has " +
                        std::to_string(problem_.objective_count()));
  }
  error = CheckReferencePoint(options_.reference_point, problem_.objective_count());
  if (!error.empty()) throw UserError(SourceLocation{}, "reference_point", error);
  for (const auto& point : options_.initial_points) {
    if (point.size() != problem_.dimension())
      throw UserError(SourceLocation{}, "optimizer", "an initial point of the wrong dimension");
  }
}

ParetoSummary Nsga2::Run() {
  const auto start_time = std::chrono::steady_clock::now();
  const size_t n = problem_.dimension();
  const size_t population = static_cast<size_t>(options_.population);
  const int generations = options_.max_evaluations / options_.population;
  const double mutation = options_.mutation_probability > 0.0
                              ? options_.mutation_probability
                              : 1.0 / static_cast<double>(std::max<size_t>(n, 1));
  ParetoSummary summary;
  summary.algorithm = "nsga2";
  summary.reference_point = options_.reference_point;
  GenerationEvaluator evaluator(problem_, options_, &summary);

  // Generation 0: a Latin hypercube of the box (even coverage of every
  // variable), its first members replaced by the warm start's points.
  auto units = LatinHypercube(population, n, GenerationSeed(options_.seed, 0));
  std::copy(options_.initial_points.begin(), options_.initial_points.end(), units.begin());
  auto results = evaluator.Evaluate(units, {});
  bool stopped = BatchEvaluator::AnySkipped(results);
  std::vector<Individual> parents = Survive(Join({}, std::move(units), std::move(results)),
                                            population, options_.constraint_tolerance);
  if (!stopped) summary.generations = 1;
  for (int g = 1; g < generations && !stopped; ++g) {
    if (StopRequested()) {
      stopped = true;
      break;
    }
    Random random(GenerationSeed(options_.seed, g));
    units = Offspring(parents, options_, mutation, random);
    results = evaluator.Evaluate(units, parents);
    // A generation cut short by a stop request keeps the children it evaluated.
    stopped = BatchEvaluator::AnySkipped(results);
    parents = Survive(Join(std::move(parents), std::move(units), std::move(results)), population,
                      options_.constraint_tolerance);
    if (!stopped) ++summary.generations;
  }

  summary.SetFront(options_.archive ? evaluator.ArchiveFront() : evaluator.FrontOf(parents));
  std::ostringstream message;
  if (!summary.front.feasible) {
    summary.termination = ParetoTermination::kNoFeasiblePoint;
    message << (summary.evaluations == 0 ? "no design evaluated"
                : summary.front.empty()  ? "every evaluation failed"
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
  summary.message = message.str();
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return summary;
}

ParetoSummary MinimizeNsga2(const Problem& problem, const Nsga2Options& options) {
  return Nsga2(problem, options).Run();
}

}  // namespace railopt::optim
