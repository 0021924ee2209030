// Probability distributions of uncertain inputs, and their joint distribution
// through a Gaussian copula. Method code: it knows nothing of models.
//
// A sample is drawn as independent uniforms u in (0, 1)^k and mapped to the
// inputs' values. Independent inputs: x_i = F_i^-1(u_i). Correlated inputs
// (a Gaussian copula, the Nataf transform's model): the normal scores
// z = Phi^-1(u) of a group of correlated inputs become z' = L z, with L L^T
// the group's correlation matrix R (Cholesky), and x_i = F_i^-1(Phi(z'_i)).
// R is the correlation of the normal scores: for normal inputs it is their
// correlation; for others, their rank correlation is (6/pi) asin(R/2).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace railopt::optim {

// Phi and Phi^-1 of the standard normal distribution. NormalQuantile:
// Wichura's AS 241 (PPND16), relative error ~1e-16 on (0, 1); -inf at 0,
// +inf at 1.
double NormalCdf(double z);
double NormalQuantile(double p);

class Distribution {
 public:
  virtual ~Distribution() = default;
  virtual std::string_view name() const = 0;
  // F^-1(p), p in (0, 1).
  virtual double Quantile(double p) const = 0;
  virtual double Cdf(double x) const = 0;
  virtual double Mean() const = 0;
  virtual double StandardDeviation() const = 0;
  // The support [lower, upper] (infinite where unbounded).
  virtual double lower() const = 0;
  virtual double upper() const = 0;
};

// The distributions by name (uniform, normal, lognormal, triangular) and the
// parameters each takes.
struct DistributionParameters {
  double lower = 0.0, upper = 0.0;  // uniform, triangular
  double mode = 0.0;                // triangular
  double mean = 0.0, std = 0.0;     // normal; lognormal: of the input itself
};
// nullptr for an unknown name. Throws std::invalid_argument with the reason
// for parameters the distribution cannot take (lower >= upper, std <= 0, a
// lognormal mean <= 0, a mode outside the bounds).
std::unique_ptr<Distribution> MakeDistribution(std::string_view name,
                                               const DistributionParameters& parameters);
std::vector<std::string> DistributionNames();
// The parameters a distribution named `name` takes ("lower", "upper", ...).
std::vector<std::string> DistributionParameterNames(std::string_view name);

struct Correlation {
  size_t a = 0, b = 0;  // input indices, a != b
  double rho = 0.0;     // of the normal scores, in (-1, 1)
};

class JointDistribution {
 public:
  // Throws std::invalid_argument for a correlation of an input with itself,
  // twice, out of (-1, 1), or a correlation matrix that is not positive
  // definite (which inputs' group).
  JointDistribution(std::vector<std::unique_ptr<Distribution>> marginals,
                    std::vector<Correlation> correlations);

  size_t size() const { return marginals_.size(); }
  const Distribution& marginal(size_t i) const { return *marginals_[i]; }
  // The groups of inputs linked by correlations (connected components; an
  // independent input is a group of its own), in input order. Independent
  // groups carry Sobol indices of their own (their inputs' together).
  const std::vector<std::vector<size_t>>& groups() const { return groups_; }
  bool correlated() const { return groups_.size() < marginals_.size(); }
  // The inputs' values at independent uniforms u in (0, 1)^size().
  std::vector<double> Values(const std::vector<double>& u) const;

 private:
  std::vector<std::unique_ptr<Distribution>> marginals_;
  std::vector<std::vector<size_t>> groups_;
  std::vector<std::vector<double>> cholesky_;  // per group, lower triangle, row-major
};

}  // namespace railopt::optim
