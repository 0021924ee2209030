#include <railopt/optim/sensitivity.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include <railopt/core/error.h>
#include <railopt/optim/design_space.h>

namespace railopt::optim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// (k + 1/2) 2^-53 for the top 53 bits k of a draw: in (0, 1), symmetric.
double OpenUnitDraw(std::mt19937_64& generator) {
  return (static_cast<double>(generator() >> 11) + 0.5) * 0x1.0p-53;
}

size_t IndexDraw(std::mt19937_64& generator, size_t count) {
  return std::min(count - 1,
                  static_cast<size_t>(OpenUnitDraw(generator) * static_cast<double>(count)));
}

// Type 7 quantile of sorted values.
double SortedQuantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double h = p * static_cast<double>(sorted.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(h));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (h - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

Interval Percentiles(std::vector<double> replicates, double confidence) {
  std::erase_if(replicates, [](double v) { return !std::isfinite(v); });
  std::sort(replicates.begin(), replicates.end());
  return {SortedQuantile(replicates, 0.5 * (1.0 - confidence)),
          SortedQuantile(replicates, 0.5 * (1.0 + confidence))};
}

// The indices of every factor from the rows `rows` (indices into the
// evaluated rows, repeated in a bootstrap resample).
struct SobolRows {
  std::vector<double> a, b;
  std::vector<std::vector<double>> ab;  // [factor][row]
};

std::vector<SobolIndex> SobolFromRows(const SobolRows& r, const std::vector<size_t>& rows,
                                      double* variance) {
  const double n = static_cast<double>(rows.size());
  double mean = 0.0;
  for (size_t j : rows) mean += r.a[j] + r.b[j];
  mean /= 2.0 * n;
  double v = 0.0;
  for (size_t j : rows) v += (r.a[j] - mean) * (r.a[j] - mean) + (r.b[j] - mean) * (r.b[j] - mean);
  v /= 2.0 * n - 1.0;
  if (variance != nullptr) *variance = v;
  std::vector<SobolIndex> indices(r.ab.size());
  for (size_t g = 0; g < r.ab.size(); ++g) {
    double first = 0.0, total = 0.0;
    for (size_t j : rows) {
      const double d = r.ab[g][j] - r.a[j];
      // f(B) centred by the mean: the same expectation (E[f(AB) - f(A)] = 0)
      // without the variance f0^2 adds when the mean is large beside the
      // spread (a ride metric: 0.07 g +- 0.006 widened S's interval 40-fold).
      first += (r.b[j] - mean) * d;
      total += d * d;
    }
    indices[g].first = first / n / v;
    indices[g].total = total / (2.0 * n) / v;
  }
  return indices;
}

}  // namespace

std::vector<std::vector<double>> OpenUnitSamples(size_t count, size_t dimension,
                                                 std::uint64_t seed) {
  // UniformSamples' k 2^-53 moved by half a step: OpenUnitDraw's (k + 1/2)
  // 2^-53, the same rounding of the same real number, bit for bit.
  auto points = UniformSamples(count, dimension, seed);
  for (auto& point : points) {
    for (auto& u : point) u += 0x1.0p-54;
  }
  return points;
}

SaltelliPlan MakeSaltelliPlan(size_t samples, std::vector<std::vector<size_t>> factors,
                              size_t dimension, std::uint64_t seed) {
  SaltelliPlan plan;
  plan.samples = samples;
  plan.factors = std::move(factors);
  // One stream for A and B side by side: row j of A and of B are independent.
  const auto ab = OpenUnitSamples(samples, 2 * dimension, seed);
  plan.points.reserve(samples * (plan.factors.size() + 2));
  for (size_t j = 0; j < samples; ++j)
    plan.points.emplace_back(ab[j].begin(), ab[j].begin() + static_cast<long>(dimension));
  for (size_t j = 0; j < samples; ++j)
    plan.points.emplace_back(ab[j].begin() + static_cast<long>(dimension), ab[j].end());
  for (const auto& factor : plan.factors) {
    for (size_t j = 0; j < samples; ++j) {
      std::vector<double> point = plan.points[plan.a(j)];
      for (size_t i : factor) point[i] = plan.points[plan.b(j)][i];
      plan.points.push_back(std::move(point));
    }
  }
  return plan;
}

SobolEstimate EstimateSobol(const SaltelliPlan& plan, const std::vector<double>& values,
                            const BootstrapOptions& bootstrap) {
  RAILOPT_CHECK(values.size() == plan.points.size(), "one value per plan point");
  const size_t k = plan.factors.size();
  SobolRows rows;
  rows.ab.resize(k);
  for (size_t j = 0; j < plan.samples; ++j) {
    bool finite = std::isfinite(values[plan.a(j)]) && std::isfinite(values[plan.b(j)]);
    for (size_t g = 0; g < k && finite; ++g) finite = std::isfinite(values[plan.ab(g, j)]);
    if (!finite) continue;
    rows.a.push_back(values[plan.a(j)]);
    rows.b.push_back(values[plan.b(j)]);
    for (size_t g = 0; g < k; ++g) rows.ab[g].push_back(values[plan.ab(g, j)]);
  }
  SobolEstimate estimate;
  estimate.rows_used = rows.a.size();
  if (estimate.rows_used < 2) return estimate;
  std::vector<size_t> all(estimate.rows_used);
  std::iota(all.begin(), all.end(), size_t{0});
  estimate.factors = SobolFromRows(rows, all, &estimate.variance);
  estimate.defined = estimate.variance > 0.0 && std::isfinite(estimate.variance);
  if (!estimate.defined) {
    estimate.factors.clear();
    return estimate;
  }
  std::mt19937_64 generator(bootstrap.seed);
  std::vector<std::vector<double>> first(k), total(k);
  std::vector<size_t> resample(estimate.rows_used);
  for (size_t b = 0; b < bootstrap.resamples; ++b) {
    for (auto& j : resample) j = IndexDraw(generator, estimate.rows_used);
    const auto replicate = SobolFromRows(rows, resample, nullptr);
    for (size_t g = 0; g < k; ++g) {
      first[g].push_back(replicate[g].first);
      total[g].push_back(replicate[g].total);
    }
  }
  for (size_t g = 0; g < k; ++g) {
    estimate.factors[g].first_ci = Percentiles(std::move(first[g]), bootstrap.confidence);
    estimate.factors[g].total_ci = Percentiles(std::move(total[g]), bootstrap.confidence);
  }
  return estimate;
}

MorrisPlan MakeMorrisPlan(size_t trajectories, size_t levels, size_t factors, std::uint64_t seed) {
  RAILOPT_CHECK(levels >= 2 && levels % 2 == 0, "Morris levels must be even");
  MorrisPlan plan;
  plan.trajectories = trajectories;
  plan.factors = factors;
  plan.levels = levels;
  const double spacing = 1.0 / static_cast<double>(levels - 1);
  const size_t jump = levels / 2;  // Delta in grid steps
  plan.delta = static_cast<double>(jump) * spacing;
  std::mt19937_64 generator(seed);
  std::vector<size_t> order(factors);
  for (size_t r = 0; r < trajectories; ++r) {
    // A random grid point; each factor then moves up from the lower half of
    // the levels and down from the upper half, so every level is reachable.
    std::vector<size_t> level(factors);
    for (auto& l : level) l = IndexDraw(generator, levels);
    std::iota(order.begin(), order.end(), size_t{0});
    for (size_t i = factors; i > 1; --i) std::swap(order[i - 1], order[IndexDraw(generator, i)]);
    auto point_of = [&] {
      std::vector<double> x(factors);
      for (size_t i = 0; i < factors; ++i) x[i] = static_cast<double>(level[i]) * spacing;
      return x;
    };
    plan.points.push_back(point_of());
    for (size_t t = 0; t < factors; ++t) {
      const size_t i = order[t];
      const bool up = level[i] < jump;
      level[i] = up ? level[i] + jump : level[i] - jump;
      plan.moved.push_back(i);
      plan.step.push_back(up ? plan.delta : -plan.delta);
      plan.points.push_back(point_of());
    }
  }
  return plan;
}

std::vector<MorrisEffect> EstimateMorris(const MorrisPlan& plan, const std::vector<double>& values,
                                         const BootstrapOptions& bootstrap) {
  RAILOPT_CHECK(values.size() == plan.points.size(), "one value per plan point");
  std::vector<std::vector<double>> effects(plan.factors);
  for (size_t r = 0; r < plan.trajectories; ++r) {
    for (size_t t = 0; t < plan.factors; ++t) {
      const double before = values[plan.point(r, t)], after = values[plan.point(r, t + 1)];
      if (!std::isfinite(before) || !std::isfinite(after)) continue;
      const size_t s = r * plan.factors + t;
      effects[plan.moved[s]].push_back((after - before) / plan.step[s]);
    }
  }
  std::mt19937_64 generator(bootstrap.seed);
  std::vector<MorrisEffect> result(plan.factors);
  for (size_t i = 0; i < plan.factors; ++i) {
    const auto& e = effects[i];
    MorrisEffect& m = result[i];
    m.effects = e.size();
    if (e.empty()) {
      m.mu = m.mu_star = m.sigma = kNaN;
      m.mu_star_ci = {kNaN, kNaN};
      continue;
    }
    const double n = static_cast<double>(e.size());
    for (double v : e) {
      m.mu += v / n;
      m.mu_star += std::fabs(v) / n;
    }
    double squares = 0.0;
    for (double v : e) squares += (v - m.mu) * (v - m.mu);
    m.sigma = e.size() > 1 ? std::sqrt(squares / (n - 1.0)) : 0.0;
    std::vector<double> replicates;
    replicates.reserve(bootstrap.resamples);
    for (size_t b = 0; b < bootstrap.resamples; ++b) {
      double sum = 0.0;
      for (size_t draw = 0; draw < e.size(); ++draw) {
        sum += std::fabs(e[IndexDraw(generator, e.size())]);
      }
      replicates.push_back(sum / n);
    }
    m.mu_star_ci = Percentiles(std::move(replicates), bootstrap.confidence);
  }
  return result;
}

SampleStatistics Statistics(const std::vector<double>& values) {
  std::vector<double> finite;
  finite.reserve(values.size());
  for (double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  SampleStatistics s;
  s.count = finite.size();
  if (finite.empty()) {
    s.mean = s.std = s.q05 = s.q50 = s.q95 = kNaN;
    return s;
  }
  const double n = static_cast<double>(finite.size());
  s.mean = std::accumulate(finite.begin(), finite.end(), 0.0) / n;
  double squares = 0.0;
  for (double v : finite) squares += (v - s.mean) * (v - s.mean);
  s.std = finite.size() > 1 ? std::sqrt(squares / (n - 1.0)) : 0.0;
  std::sort(finite.begin(), finite.end());
  s.q05 = SortedQuantile(finite, 0.05);
  s.q50 = SortedQuantile(finite, 0.50);
  s.q95 = SortedQuantile(finite, 0.95);
  return s;
}

}  // namespace railopt::optim
