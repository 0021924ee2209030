// Analytic problems with known optima for the optimizer tests.
#pragma once

#include <atomic>
#include <cmath>
#include <memory>

#include <railopt/optim/problem.h>

namespace railopt::optim::testing {

// Rosenbrock in [-2, 2]^2: minimum 0 at (1, 1).
class Rosenbrock final : public Problem {
 public:
  std::string name() const override { return "rosenbrock"; }
  size_t dimension() const override { return 2; }
  std::vector<double> lower_bounds() const override { return {-2.0, -2.0}; }
  std::vector<double> upper_bounds() const override { return {2.0, 2.0}; }
  FitnessResult Fitness(const std::vector<double>& x) const override {
    FitnessResult r;
    r.objective = 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
    return r;
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::unique_ptr<Problem> Clone() const override { return std::make_unique<Rosenbrock>(*this); }
};

// Hock-Schittkowski 71: min x1 x4 (x1 + x2 + x3) + x3, x1 x2 x3 x4 >= 25,
// sum xi^2 = 40, 1 <= xi <= 5. Optimum 17.0140173 at (1, 4.7429994, 3.8211503, 1.3794082).
class Hs071 final : public Problem {
 public:
  std::string name() const override { return "hs071"; }
  size_t dimension() const override { return 4; }
  std::vector<double> lower_bounds() const override { return {1, 1, 1, 1}; }
  std::vector<double> upper_bounds() const override { return {5, 5, 5, 5}; }
  size_t constraint_count() const override { return 1; }
  size_t equality_constraint_count() const override { return 1; }
  FitnessResult Fitness(const std::vector<double>& x) const override {
    FitnessResult r;
    r.objective = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    // Scaled so that a unit violation is of the order of the objective.
    r.constraints = {(25.0 - x[0] * x[1] * x[2] * x[3]) / 25.0};
    r.equalities = {(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 40.0) / 40.0};
    return r;
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::unique_ptr<Problem> Clone() const override { return std::make_unique<Hs071>(*this); }
};

// A sphere whose evaluation fails (like an unstable design) in part of the box:
// minimum 0 at (0.3, 0.3), failure where x0 > 0.6.
class SphereWithFailures final : public Problem {
 public:
  std::string name() const override { return "sphere-with-failures"; }
  size_t dimension() const override { return 2; }
  std::vector<double> lower_bounds() const override { return {0.0, 0.0}; }
  std::vector<double> upper_bounds() const override { return {1.0, 1.0}; }
  FitnessResult Fitness(const std::vector<double>& x) const override {
    if (x[0] > 0.6) return FitnessResult::Failed(EvaluationStatus::kUnstable, "x0 > 0.6");
    FitnessResult r;
    r.objective = std::pow(x[0] - 0.3, 2) + std::pow(x[1] - 0.3, 2);
    return r;
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::unique_ptr<Problem> Clone() const override {
    return std::make_unique<SphereWithFailures>(*this);
  }
};

}  // namespace railopt::optim::testing
