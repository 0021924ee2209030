// Which inputs matter: variance-based sensitivity (Sobol indices) and
// elementary-effects screening (Morris) of an output to uncertain inputs, and
// the statistics of a sampled output. Method code: points in the unit cube
// (independent uniforms; include/railopt/optim/distributions.h maps them to values) and
// output values in, estimates out.
//
// Sobol (Saltelli et al. 2010, "Variance based sensitivity analysis of model
// output", Comput. Phys. Commun. 181): A and B are independent samples of N
// points; AB_g is A with the columns of factor g taken from B. With
// f0 and V = Var(Y) the mean and variance over the 2N points of A and B
// (centring f(B) by f0 keeps the estimator unbiased and its variance that of
// the output's spread, not of its mean):
//   first order  S_g  = (1/N) sum_j (f(B)_j - f0) (f(AB_g)_j - f(A)_j) / V  (Saltelli 2010, b)
//   total        ST_g = (1/2N) sum_j (f(A)_j - f(AB_g)_j)^2 / V        (Jansen 1999, eq f)
// A factor is a group of inputs (one input, or inputs correlated with each
// other: the indices of the group, Jacques et al. 2006). Cost: N (k + 2)
// evaluations for k factors. Intervals: the percentile bootstrap over the N
// rows (each resample recomputes V and every index).
//
// Morris (1991; mu* of Campolongo et al. 2007): r trajectories of k + 1 points
// on a p-level grid of [0, 1]^k, each step moving one factor by
// Delta = p / (2 (p - 1)); the elementary effect of factor i is
// (f(x + Delta e_i) - f(x)) / Delta, and mu, mu* (mean of |effect|) and sigma
// are over the r effects. Cost: r (k + 1) evaluations.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace railopt::optim {

struct Interval {
  double lower = 0.0, upper = 0.0;
};

struct BootstrapOptions {
  size_t resamples = 1000;
  double confidence = 0.95;  // of the percentile intervals
  std::uint64_t seed = 1;
};

// Draws in (0, 1), never 0 or 1 (where quantiles of unbounded distributions
// are infinite), from std::mt19937_64(seed): the same on every platform.
std::vector<std::vector<double>> OpenUnitSamples(size_t count, size_t dimension,
                                                 std::uint64_t seed);

struct SaltelliPlan {
  size_t samples = 0;                        // N
  std::vector<std::vector<size_t>> factors;  // each factor's coordinates
  // A, then B, then AB_0 .. AB_{k-1}: N points each.
  std::vector<std::vector<double>> points;
  size_t a(size_t j) const { return j; }
  size_t b(size_t j) const { return samples + j; }
  size_t ab(size_t factor, size_t j) const { return (2 + factor) * samples + j; }
};
// `factors`: a partition of the coordinates 0 .. dimension - 1.
SaltelliPlan MakeSaltelliPlan(size_t samples, std::vector<std::vector<size_t>> factors,
                              size_t dimension, std::uint64_t seed);

struct SobolIndex {
  double first = 0.0, total = 0.0;
  Interval first_ci, total_ci;
};
struct SobolEstimate {
  bool defined = false;   // false: no row evaluated, or the output is constant
  size_t rows_used = 0;   // rows j whose every point evaluated (finite values)
  double variance = 0.0;  // V
  std::vector<SobolIndex> factors;
};
// `values[p]`: the output at plan point p; NaN where the evaluation failed,
// which drops that row j from A, B and every AB_g.
SobolEstimate EstimateSobol(const SaltelliPlan& plan, const std::vector<double>& values,
                            const BootstrapOptions& bootstrap);

struct MorrisPlan {
  size_t trajectories = 0, factors = 0, levels = 0;
  double delta = 0.0;
  std::vector<std::vector<double>> points;  // r (k + 1), trajectory-major, grid coordinates
  // Step t of trajectory r (point (r, t) to (r, t + 1)) moves factor
  // moved[r k + t] by step[r k + t] (+-delta).
  std::vector<size_t> moved;
  std::vector<double> step;
  size_t point(size_t r, size_t t) const { return r * (factors + 1) + t; }
};
// `levels` even and >= 2.
MorrisPlan MakeMorrisPlan(size_t trajectories, size_t levels, size_t factors, std::uint64_t seed);

struct MorrisEffect {
  size_t effects = 0;  // elementary effects whose two points evaluated
  double mu = 0.0, mu_star = 0.0, sigma = 0.0;
  Interval mu_star_ci;  // percentile bootstrap over the effects
};
// Per factor; `values` as for EstimateSobol.
std::vector<MorrisEffect> EstimateMorris(const MorrisPlan& plan, const std::vector<double>& values,
                                         const BootstrapOptions& bootstrap);

struct SampleStatistics {
  size_t count = 0;              // finite values
  double mean = 0.0, std = 0.0;  // std: with the n - 1 divisor
  double q05 = 0.0, q50 = 0.0, q95 = 0.0;
};
// Of the finite values. Quantiles: linear interpolation between order
// statistics (Hyndman and Fan's type 7, numpy's default).
SampleStatistics Statistics(const std::vector<double>& values);

}  // namespace railopt::optim
