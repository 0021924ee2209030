// A design study file as an optimization problem, for optimizers other than
// railopt's own: pagmo/pygmo, scipy.optimize, Optuna, a script's loop. The
// variables, their bounds and scales, the `set` overrides, the objectives and
// the constraints are the study file's, read by the study's own kind (optimize
// or pareto), so they cannot drift from it; the optimizer settings are not part
// of the problem. docs/library.md has the contract and the adapters.
//
// The member names are pagmo's user-defined problem (fitness, get_bounds,
// get_nobj, get_nec, get_nic, batch_fitness, has_batch_fitness, get_name), so
// `pagmo::problem{StudyProblem(...)}` works as it is. A fitness vector is
// pagmo's: the objectives (minimized), then the inequality constraints, each
// feasible when <= 0 (include/railopt/optim/goals.h: (metric - max) / |max| or
// (min - metric) / |min|). A design that fails to evaluate is not an error:
// each of its entries is 1e6, what railopt's own optimizers are told
// (docs/optimization.md); Evaluate() says why it failed.
//
// Thread safety: the const members may be called concurrently. A copy owns a
// clone of the problem (pagmo copies a problem per thread).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <railopt/optim/design_space.h>
#include <railopt/optim/goals.h>
#include <railopt/optim/problem.h>
#include <railopt/runner/study/study_file.h>

namespace railopt::runner {

// The coordinates of a problem's points: the unit box of railopt's own
// optimizers ([0, 1] per variable, log-scaled variables mapped
// logarithmically), or the variables' values in their keys' units.
enum class Coordinates { kUnitBox, kPhysical };

class StudyProblem {
 public:
  // `study`: an optimize or pareto study file; `sets` apply as `--set` does.
  // threads <= 0: batch_fitness uses all cores. Throws UserError naming the
  // file and key for bad input, and for a study that states no objective (a
  // sweep, a sensitivity study, a model study).
  explicit StudyProblem(const std::string& study, const std::vector<Assignment>& sets = {},
                        Coordinates coordinates = Coordinates::kUnitBox, int threads = 0);
  // An empty problem (no variables): pagmo requires a default-constructible
  // problem type. Calling fitness on it is an error.
  StudyProblem();
  StudyProblem(const StudyProblem& other);
  StudyProblem& operator=(const StudyProblem& other);
  StudyProblem(StudyProblem&&) noexcept;
  StudyProblem& operator=(StudyProblem&&) noexcept;
  ~StudyProblem();

  // pagmo's user-defined problem.
  std::vector<double> fitness(const std::vector<double>& x) const;
  // Points concatenated (pagmo's layout: dimension() values per point), the
  // fitness vectors concatenated in the same order, on OpenMP threads.
  std::vector<double> batch_fitness(const std::vector<double>& points) const;
  bool has_batch_fitness() const { return true; }
  std::pair<std::vector<double>, std::vector<double>> get_bounds() const;
  std::size_t get_nobj() const;
  std::size_t get_nec() const { return 0; }
  std::size_t get_nic() const;
  std::string get_name() const;

  // The study's own description of the problem.
  std::size_t dimension() const;
  Coordinates coordinates() const { return coordinates_; }
  const optim::DesignSpace& space() const;
  // The objectives' names: the metrics a pareto study minimizes together, or
  // "objective" for an optimize study's weighted sum (its terms: terms()).
  const std::vector<std::string>& objective_names() const;
  const std::vector<optim::ObjectiveTerm>& terms() const;
  const std::vector<optim::MetricConstraint>& constraints() const;
  // [optimizer] constraint_tolerance: a constraint <= it counts as satisfied.
  double constraint_tolerance() const;
  const std::string& study_path() const;

  // Points between this problem's coordinates and values in the keys' units.
  std::vector<double> ToValues(const std::vector<double>& x) const;
  std::vector<double> FromValues(const std::vector<double>& values) const;

  // The full evaluation of x (status, reason, every metric), as railopt's
  // optimizers see it; and of many points on OpenMP threads, in input order.
  optim::FitnessResult Evaluate(const std::vector<double>& x) const;
  std::vector<optim::FitnessResult> Evaluate(const std::vector<std::vector<double>>& points) const;
  // The fitness vector of an evaluation (the failed value for a failed point).
  std::vector<double> FitnessVector(const optim::FitnessResult& result) const;

  // The problem railopt's own drivers search (unit box), e.g. for optim::Nsga2.
  const optim::Problem& problem() const;

 private:
  struct Definition;
  std::vector<double> UnitPoint(const std::vector<double>& x) const;

  std::shared_ptr<const Definition> definition_;  // immutable, shared by copies
  std::unique_ptr<optim::Problem> problem_;       // one per copy (Clone)
  Coordinates coordinates_ = Coordinates::kUnitBox;
  int threads_ = 0;
};

}  // namespace railopt::runner
