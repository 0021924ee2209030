#include <railopt/optim/distributions.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace railopt::optim {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// sum_i c[i] r^i, Horner's scheme.
template <size_t N>
double Polynomial(const double (&c)[N], double r) {
  double value = 0.0;
  for (size_t i = N; i-- > 0;) value = value * r + c[i];
  return value;
}

// Wichura (1988), AS 241 PPND16: the published coefficients in full (a
// truncated coefficient turns a 1e-16 method into a 1e-9 one).
constexpr double kCentralA[] = {3.3871328727963666080e0,  1.3314166789178437745e+2,
                                1.9715909503065514427e+3, 1.3731693765509461125e+4,
                                4.5921953931549871457e+4, 6.7265770927008700853e+4,
                                3.3430575583588128105e+4, 2.5090809287301226727e+3};
constexpr double kCentralB[] = {1.0,
                                4.2313330701600911252e+1,
                                6.8718700749205790830e+2,
                                5.3941960214247511077e+3,
                                2.1213794301586595867e+4,
                                3.9307895800092710610e+4,
                                2.8729085735721942674e+4,
                                5.2264952788528545610e+3};
constexpr double kShoulderC[] = {1.42343711074968357734e0,  4.63033784615654529590e0,
                                 5.76949722146069140550e0,  3.64784832476320460504e0,
                                 1.27045825245236838258e0,  2.41780725177450611770e-1,
                                 2.27238449892691845833e-2, 7.74545014278341407640e-4};
constexpr double kShoulderD[] = {1.0,
                                 2.05319162663775882187e0,
                                 1.67638483018380384940e0,
                                 6.89767334985100004550e-1,
                                 1.48103976427480074590e-1,
                                 1.51986665636164571966e-2,
                                 5.47593808499534494600e-4,
                                 1.05075007164441684324e-9};
constexpr double kTailE[] = {6.65790464350110377720e0,  5.46378491116411436990e0,
                             1.78482653991729133580e0,  2.96560571828504891230e-1,
                             2.65321895265761230930e-2, 1.24266094738807843860e-3,
                             2.71155556874348757815e-5, 2.01033439929228813265e-7};
constexpr double kTailF[] = {1.0,
                             5.99832206555887937690e-1,
                             1.36929880922735805310e-1,
                             1.48753612908506148525e-2,
                             7.86869131145613259100e-4,
                             1.84631831751005468180e-5,
                             1.42151175831644588870e-7,
                             2.04426310338993978564e-15};

class Uniform final : public Distribution {
 public:
  Uniform(double a, double b) : a_(a), b_(b) {}
  std::string_view name() const override { return "uniform"; }
  double Quantile(double p) const override { return a_ + p * (b_ - a_); }
  double Cdf(double x) const override { return std::clamp((x - a_) / (b_ - a_), 0.0, 1.0); }
  double Mean() const override { return 0.5 * (a_ + b_); }
  double StandardDeviation() const override { return (b_ - a_) / std::sqrt(12.0); }
  double lower() const override { return a_; }
  double upper() const override { return b_; }

 private:
  double a_, b_;
};

class Normal final : public Distribution {
 public:
  Normal(double mean, double std) : mean_(mean), std_(std) {}
  std::string_view name() const override { return "normal"; }
  double Quantile(double p) const override { return mean_ + std_ * NormalQuantile(p); }
  double Cdf(double x) const override { return NormalCdf((x - mean_) / std_); }
  double Mean() const override { return mean_; }
  double StandardDeviation() const override { return std_; }
  double lower() const override { return -kInfinity; }
  double upper() const override { return kInfinity; }

 private:
  double mean_, std_;
};

// Given by the input's own mean m and standard deviation s: ln X is normal
// with sigma^2 = ln(1 + (s/m)^2) and mu = ln m - sigma^2 / 2.
class LogNormal final : public Distribution {
 public:
  LogNormal(double mean, double std)
      : mean_(mean),
        std_(std),
        sigma_(std::sqrt(std::log1p((std / mean) * (std / mean)))),
        mu_(std::log(mean) - 0.5 * sigma_ * sigma_) {}
  std::string_view name() const override { return "lognormal"; }
  double Quantile(double p) const override { return std::exp(mu_ + sigma_ * NormalQuantile(p)); }
  double Cdf(double x) const override {
    return x <= 0.0 ? 0.0 : NormalCdf((std::log(x) - mu_) / sigma_);
  }
  double Mean() const override { return mean_; }
  double StandardDeviation() const override { return std_; }
  double lower() const override { return 0.0; }
  double upper() const override { return kInfinity; }

 private:
  double mean_, std_, sigma_, mu_;
};

class Triangular final : public Distribution {
 public:
  Triangular(double a, double c, double b) : a_(a), c_(c), b_(b), fc_((c - a) / (b - a)) {}
  std::string_view name() const override { return "triangular"; }
  double Quantile(double p) const override {
    if (p < fc_) return a_ + std::sqrt(p * (b_ - a_) * (c_ - a_));
    return b_ - std::sqrt((1.0 - p) * (b_ - a_) * (b_ - c_));
  }
  double Cdf(double x) const override {
    if (x <= a_) return 0.0;
    if (x >= b_) return 1.0;
    if (x <= c_) return (x - a_) * (x - a_) / ((b_ - a_) * (c_ - a_));
    return 1.0 - (b_ - x) * (b_ - x) / ((b_ - a_) * (b_ - c_));
  }
  double Mean() const override { return (a_ + b_ + c_) / 3.0; }
  double StandardDeviation() const override {
    return std::sqrt((a_ * a_ + b_ * b_ + c_ * c_ - a_ * b_ - a_ * c_ - b_ * c_) / 18.0);
  }
  double lower() const override { return a_; }
  double upper() const override { return b_; }

 private:
  double a_, c_, b_, fc_;
};

void Require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

struct Kind {
  std::string_view name;
  std::vector<std::string> parameters;
  std::function<std::unique_ptr<Distribution>(const DistributionParameters&)> make;
};

const std::vector<Kind>& Kinds() {
  static const std::vector<Kind> kinds = {
      {"uniform",
       {"lower", "upper"},
       [](const DistributionParameters& p) -> std::unique_ptr<Distribution> {
         Require(p.lower < p.upper, "lower must be below upper");
         return std::make_unique<Uniform>(p.lower, p.upper);
       }},
      {"normal",
       {"mean", "std"},
       [](const DistributionParameters& p) -> std::unique_ptr<Distribution> {
         Require(p.std > 0.0, "std must be > 0");
         return std::make_unique<Normal>(p.mean, p.std);
       }},
      {"lognormal",
       {"mean", "std"},
       [](const DistributionParameters& p) -> std::unique_ptr<Distribution> {
         Require(p.mean > 0.0, "a lognormal input's mean must be > 0");
         Require(p.std > 0.0, "std must be > 0");
         return std::make_unique<LogNormal>(p.mean, p.std);
       }},
      {"triangular",
       {"lower", "mode", "upper"},
       [](const DistributionParameters& p) -> std::unique_ptr<Distribution> {
         Require(p.lower < p.upper, "lower must be below upper");
         Require(p.lower <= p.mode && p.mode <= p.upper, "mode must lie in [lower, upper]");
         return std::make_unique<Triangular>(p.lower, p.mode, p.upper);
       }},
  };
  return kinds;
}

const Kind* FindKind(std::string_view name) {
  for (const auto& kind : Kinds()) {
    if (kind.name == name) return &kind;
  }
  return nullptr;
}

}  // namespace

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double NormalQuantile(double p) {
  if (p <= 0.0) return -kInfinity;
  if (p >= 1.0) return kInfinity;
  const double q = p - 0.5;
  if (std::fabs(q) <= 0.425) {
    const double r = 0.180625 - q * q;
    return q * Polynomial(kCentralA, r) / Polynomial(kCentralB, r);
  }
  double r = std::sqrt(-std::log(q < 0.0 ? p : 1.0 - p));
  double z = 0.0;
  if (r <= 5.0) {
    r -= 1.6;
    z = Polynomial(kShoulderC, r) / Polynomial(kShoulderD, r);
  } else {
    r -= 5.0;
    z = Polynomial(kTailE, r) / Polynomial(kTailF, r);
  }
  return q < 0.0 ? -z : z;
}

std::unique_ptr<Distribution> MakeDistribution(std::string_view name,
                                               const DistributionParameters& parameters) {
  const Kind* kind = FindKind(name);
  return kind == nullptr ? nullptr : kind->make(parameters);
}

std::vector<std::string> DistributionNames() {
  std::vector<std::string> names;
  for (const auto& kind : Kinds()) names.emplace_back(kind.name);
  return names;
}

std::vector<std::string> DistributionParameterNames(std::string_view name) {
  const Kind* kind = FindKind(name);
  return kind == nullptr ? std::vector<std::string>{} : kind->parameters;
}

JointDistribution::JointDistribution(std::vector<std::unique_ptr<Distribution>> marginals,
                                     std::vector<Correlation> correlations)
    : marginals_(std::move(marginals)) {
  const size_t n = marginals_.size();
  std::vector<std::vector<double>> rho(n, std::vector<double>(n, 0.0));
  for (size_t i = 0; i < n; ++i) rho[i][i] = 1.0;
  // Groups: connected components of the correlated pairs (union-find).
  std::vector<size_t> parent(n);
  for (size_t i = 0; i < n; ++i) parent[i] = i;
  std::function<size_t(size_t)> root = [&](size_t i) {
    return parent[i] == i ? i : parent[i] = root(parent[i]);
  };
  for (const auto& c : correlations) {
    Require(c.a < n && c.b < n && c.a != c.b, "a correlation needs two different inputs");
    Require(rho[c.a][c.b] == 0.0, "a pair of inputs correlated twice");
    Require(std::isfinite(c.rho) && std::fabs(c.rho) < 1.0 && c.rho != 0.0,
            "a correlation must lie in (-1, 1) and not be 0");
    rho[c.a][c.b] = rho[c.b][c.a] = c.rho;
    parent[root(c.a)] = root(c.b);
  }
  for (size_t i = 0; i < n; ++i) {
    auto it = std::find_if(groups_.begin(), groups_.end(),
                           [&](const std::vector<size_t>& g) { return root(g[0]) == root(i); });
    if (it == groups_.end()) {
      groups_.push_back({i});
    } else {
      it->push_back(i);
    }
  }
  // Cholesky factor of each group's correlation matrix.
  for (const auto& group : groups_) {
    const size_t m = group.size();
    std::vector<double> l(m * m, 0.0);
    for (size_t i = 0; i < m; ++i) {
      for (size_t j = 0; j <= i; ++j) {
        double sum = rho[group[i]][group[j]];
        for (size_t k = 0; k < j; ++k) sum -= l[i * m + k] * l[j * m + k];
        if (i == j) {
          Require(sum > 1e-12, "the correlation matrix of inputs " + std::to_string(group[0] + 1) +
                                   ".. is not positive definite");
          l[i * m + i] = std::sqrt(sum);
        } else {
          l[i * m + j] = sum / l[j * m + j];
        }
      }
    }
    cholesky_.push_back(std::move(l));
  }
}

std::vector<double> JointDistribution::Values(const std::vector<double>& u) const {
  std::vector<double> x(marginals_.size());
  for (size_t g = 0; g < groups_.size(); ++g) {
    const auto& group = groups_[g];
    if (group.size() == 1) {  // independent: no round trip through the normal scores
      x[group[0]] = marginals_[group[0]]->Quantile(u[group[0]]);
      continue;
    }
    const size_t m = group.size();
    std::vector<double> z(m);
    for (size_t i = 0; i < m; ++i) z[i] = NormalQuantile(u[group[i]]);
    for (size_t i = 0; i < m; ++i) {
      double correlated = 0.0;
      for (size_t k = 0; k <= i; ++k) correlated += cholesky_[g][i * m + k] * z[k];
      // Inside (0, 1): Phi rounds to 1 beyond z ~ 8.3, where a quantile is infinite.
      const double p = std::clamp(NormalCdf(correlated), std::numeric_limits<double>::min(),
                                  std::nextafter(1.0, 0.0));
      x[group[i]] = marginals_[group[i]]->Quantile(p);
    }
  }
  return x;
}

}  // namespace railopt::optim
