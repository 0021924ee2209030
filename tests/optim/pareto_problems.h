// Multi-objective test problems with known Pareto fronts, for the NSGA-II and
// epsilon-constraint tests and the optim benchmark.
#pragma once

#include <atomic>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <railopt/optim/problem.h>

namespace railopt::optim::testing {

// ZDT1 (Zitzler, Deb, Thiele 2000), n variables in [0, 1]: f1 = x1,
// f2 = g (1 - sqrt(f1 / g)), g = 1 + 9 sum(x2..xn) / (n - 1). Front: g = 1,
// f2 = 1 - sqrt(f1), f1 in [0, 1]; its hypervolume against (r1, r2), r1 >= 1,
// r2 >= 1, is r1 r2 - 1/3.
//
// Optional failure regions (like unstable designs): evaluations with
// fail_low < x1 < fail_high, or with x2 > fail_x2, return ok = false. Counts
// its evaluations (thread-safe) so tests can check what was computed.
class Zdt1 final : public Problem {
 public:
  explicit Zdt1(size_t n = 30) : n_(n) {}
  Zdt1(size_t n, double fail_low, double fail_high, double fail_x2)
      : n_(n), fail_low_(fail_low), fail_high_(fail_high), fail_x2_(fail_x2) {}
  Zdt1(const Zdt1& other)
      : Problem(other),
        n_(other.n_),
        fail_low_(other.fail_low_),
        fail_high_(other.fail_high_),
        fail_x2_(other.fail_x2_) {}

  std::string name() const override { return "zdt1"; }
  size_t dimension() const override { return n_; }
  std::vector<double> lower_bounds() const override { return std::vector<double>(n_, 0.0); }
  std::vector<double> upper_bounds() const override { return std::vector<double>(n_, 1.0); }
  size_t objective_count() const override { return 2; }
  FitnessResult Fitness(const std::vector<double>& x) const override {
    count_.fetch_add(1, std::memory_order_relaxed);
    if ((x[0] > fail_low_ && x[0] < fail_high_) || x[1] > fail_x2_) {
      return FitnessResult::Failed(EvaluationStatus::kUnstable, "inside the failure region");
    }
    double sum = 0.0;
    for (size_t i = 1; i < n_; ++i) sum += x[i];
    const double g = 1.0 + 9.0 * sum / static_cast<double>(n_ - 1);
    FitnessResult r;
    r.objectives = {x[0], g * (1.0 - std::sqrt(x[0] / g))};
    return r;
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::unique_ptr<Problem> Clone() const override { return std::make_unique<Zdt1>(*this); }
  long evaluations() const { return count_.load(); }

 private:
  size_t n_;
  double fail_low_ = 2.0, fail_high_ = 2.0, fail_x2_ = 2.0;  // defaults: never fail
  mutable std::atomic<long> count_{0};
};

// SRN (Srinivas & Deb 1994), x in [-20, 20]^2: f1 = 2 + (x1-2)^2 + (x2-1)^2,
// f2 = 9 x1 - (x2-1)^2, g1 = x1^2 + x2^2 - 225 <= 0, g2 = x1 - 3 x2 + 10 <= 0.
// Constraints are scaled to order one (g1 / 225, g2 / 10).
class Srn final : public Problem {
 public:
  std::string name() const override { return "srn"; }
  size_t dimension() const override { return 2; }
  std::vector<double> lower_bounds() const override { return {-20.0, -20.0}; }
  std::vector<double> upper_bounds() const override { return {20.0, 20.0}; }
  size_t objective_count() const override { return 2; }
  size_t constraint_count() const override { return 2; }
  FitnessResult Fitness(const std::vector<double>& x) const override {
    FitnessResult r;
    r.objectives = {2.0 + std::pow(x[0] - 2.0, 2) + std::pow(x[1] - 1.0, 2),
                    9.0 * x[0] - std::pow(x[1] - 1.0, 2)};
    r.constraints = {(x[0] * x[0] + x[1] * x[1] - 225.0) / 225.0,
                     (x[0] - 3.0 * x[1] + 10.0) / 10.0};
    return r;
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::unique_ptr<Problem> Clone() const override { return std::make_unique<Srn>(*this); }
};

// Two spheres in [-1, 2]^n: f1 = |x|^2, f2 = |x - 1|^2. Pareto set x = t (1..1),
// t in [0, 1]; front sqrt(f1) + sqrt(f2) = sqrt(n), smooth and convex.
// With n = 2 its hypervolume against (r1, r2), r1 >= 2, r2 >= 2, is
// r1 r2 - 2/3 (integral of (sqrt 2 - sqrt f1)^2 over f1 in [0, 2] is 2/3).
// With three_objectives, f3 = |x - c|^2, c = (1, 0, 0, ...).
class TwoSpheres final : public Problem {
 public:
  explicit TwoSpheres(size_t n = 2, bool three_objectives = false)
      : n_(n), three_(three_objectives) {}
  std::string name() const override { return "two-spheres"; }
  size_t dimension() const override { return n_; }
  std::vector<double> lower_bounds() const override { return std::vector<double>(n_, -1.0); }
  std::vector<double> upper_bounds() const override { return std::vector<double>(n_, 2.0); }
  size_t objective_count() const override { return three_ ? 3 : 2; }
  FitnessResult Fitness(const std::vector<double>& x) const override {
    FitnessResult r;
    double a = 0.0, b = 0.0, c = 0.0;
    for (size_t i = 0; i < n_; ++i) {
      a += x[i] * x[i];
      b += (x[i] - 1.0) * (x[i] - 1.0);
      c += std::pow(x[i] - (i == 0 ? 1.0 : 0.0), 2);
    }
    r.objectives = {a, b};
    if (three_) r.objectives.push_back(c);
    return r;
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::unique_ptr<Problem> Clone() const override { return std::make_unique<TwoSpheres>(*this); }

 private:
  size_t n_;
  bool three_;
};

// DTLZ2 (Deb, Thiele, Laumanns, Zitzler 2002) with 3 objectives and n
// variables in [0, 1]: the front is the unit sphere's positive octant
// (f1^2 + f2^2 + f3^2 = 1), reached with x3..xn = 0.5. Its hypervolume against
// (r, r, r), r >= 1, is r^3 - pi / 6.
class Dtlz2 final : public Problem {
 public:
  explicit Dtlz2(size_t n = 12) : n_(n) {}
  std::string name() const override { return "dtlz2"; }
  size_t dimension() const override { return n_; }
  std::vector<double> lower_bounds() const override { return std::vector<double>(n_, 0.0); }
  std::vector<double> upper_bounds() const override { return std::vector<double>(n_, 1.0); }
  size_t objective_count() const override { return 3; }
  FitnessResult Fitness(const std::vector<double>& x) const override {
    double g = 0.0;
    for (size_t i = 2; i < n_; ++i) g += (x[i] - 0.5) * (x[i] - 0.5);
    const double a = x[0] * M_PI / 2.0, b = x[1] * M_PI / 2.0;
    FitnessResult r;
    r.objectives = {(1.0 + g) * std::cos(a) * std::cos(b), (1.0 + g) * std::cos(a) * std::sin(b),
                    (1.0 + g) * std::sin(a)};
    return r;
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::unique_ptr<Problem> Clone() const override { return std::make_unique<Dtlz2>(*this); }

 private:
  size_t n_;
};

// ZDT1 declared kBasic (like a model with scratch state): each instance must be
// used by one thread at a time. Counts calls that overlapped on one instance;
// clones share the counter.
class ExclusiveZdt1 final : public Problem {
 public:
  explicit ExclusiveZdt1(size_t n) : inner_(n), overlaps_(std::make_shared<std::atomic<long>>(0)) {}
  ExclusiveZdt1(const ExclusiveZdt1& other)
      : Problem(other), inner_(other.inner_.dimension()), overlaps_(other.overlaps_) {}
  std::string name() const override { return "exclusive-zdt1"; }
  size_t dimension() const override { return inner_.dimension(); }
  std::vector<double> lower_bounds() const override { return inner_.lower_bounds(); }
  std::vector<double> upper_bounds() const override { return inner_.upper_bounds(); }
  size_t objective_count() const override { return 2; }
  FitnessResult Fitness(const std::vector<double>& x) const override {
    if (busy_.exchange(true)) overlaps_->fetch_add(1);
    FitnessResult r = inner_.Fitness(x);
    // Widen the window in which an overlap would be seen (~ a microsecond).
    double sink = 0.0;
    for (int spin = 0; spin < 2000; ++spin)
      sink += std::sqrt(static_cast<double>(spin) + r.objectives[0]);
    sink_.store(sink, std::memory_order_relaxed);
    busy_.store(false);
    return r;
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kBasic; }
  std::unique_ptr<Problem> Clone() const override { return std::make_unique<ExclusiveZdt1>(*this); }
  long overlaps() const { return overlaps_->load(); }

 private:
  Zdt1 inner_;
  std::shared_ptr<std::atomic<long>> overlaps_;
  mutable std::atomic<bool> busy_{false};
  mutable std::atomic<double> sink_{0.0};  // keeps the spin from being optimized away
};

}  // namespace railopt::optim::testing
