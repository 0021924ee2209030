#include <railopt/signal/synthesis.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <railopt/core/error.h>
#include <railopt/signal/fft.h>

namespace railopt::signal {

bool SynthesisOptions::IsValid(std::string* error) const {
  if (!(sample_rate_hz > 0.0 && std::isfinite(sample_rate_hz))) {
    if (error) *error = "synthesis sample_rate_hz must be > 0";
    return false;
  }
  if (samples < 4) {
    if (error) *error = "synthesis samples must be >= 4";
    return false;
  }
  return true;
}

double InterpolatePsd(const ride::Spectrum& psd, double frequency_hz) {
  const std::vector<double>& f = psd.frequency_hz;
  if (f.empty() || frequency_hz < f.front() || frequency_hz > f.back()) return 0.0;
  if (f.size() == 1) return psd.psd.front();
  const auto upper = std::upper_bound(f.begin(), f.end(), frequency_hz);
  if (upper == f.end()) return psd.psd.back();
  const size_t i = static_cast<size_t>(upper - f.begin());  // f[i-1] <= frequency < f[i]
  const double u = (frequency_hz - f[i - 1]) / (f[i] - f[i - 1]);
  return psd.psd[i - 1] + u * (psd.psd[i] - psd.psd[i - 1]);
}

std::vector<std::complex<double>> SynthesisCoefficients(const ride::Spectrum& psd,
                                                        const SynthesisOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw UserError(error);
  if (!ride::IsValid(psd, &error)) throw UserError("synthesis PSD: " + error);
  const int n = options.samples;
  const size_t bins = static_cast<size_t>(n / 2 + 1);
  const double df = options.sample_rate_hz / n;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 2.0 * std::numbers::pi);
  std::vector<std::complex<double>> y(bins, {0.0, 0.0});
  for (size_t k = 1; k < bins && static_cast<double>(k) * df <= options.max_frequency_hz; ++k) {
    const bool nyquist = n % 2 == 0 && k == bins - 1;
    const double power = InterpolatePsd(psd, static_cast<double>(k) * df) * df;
    if (nyquist) {
      // A real coefficient: Y (-1)^t has variance Y^2; half the bin's power, as the
      // one-sided density's last bin stands for half a bin.
      const double amplitude = std::sqrt(0.5 * power);
      y[k] = options.method == SynthesisMethod::kGaussian
                 ? amplitude * normal(rng)
                 : (uniform(rng) < std::numbers::pi ? amplitude : -amplitude);
      continue;
    }
    if (options.method == SynthesisMethod::kGaussian) {
      const double a = normal(rng);
      const double b = normal(rng);
      y[k] = 0.5 * std::sqrt(power) * std::complex<double>(a, b);
    } else {
      y[k] = 0.5 * std::sqrt(2.0 * power) * std::polar(1.0, uniform(rng));
    }
  }
  return y;
}

std::vector<double> CoefficientsToTimeHistory(std::span<const std::complex<double>> coefficients,
                                              int samples,
                                              std::span<const std::complex<double>> transfer) {
  RAILOPT_CHECK(samples >= 2 && coefficients.size() == static_cast<size_t>(samples / 2 + 1),
                "coefficients must have samples / 2 + 1 values");
  RAILOPT_CHECK(transfer.empty() || transfer.size() == coefficients.size(),
                "one transfer value per coefficient");
  std::vector<std::complex<double>> y(coefficients.begin(), coefficients.end());
  if (!transfer.empty()) {
    for (size_t k = 0; k < y.size(); ++k) y[k] *= transfer[k];
  }
  if (samples % 2 == 0) {
    // A real signal's Nyquist term is real: keep the power of H Y, not just its real part.
    y.back() = std::abs(y.back()) * (y.back().real() < 0.0 ? -1.0 : 1.0);
  }
  return RealFft::Get(samples)->Inverse(y);
}

void CoefficientsToTimeHistoryInto(std::span<const std::complex<double>> coefficients,
                                   FftBuffer<std::complex<double>>* workspace,
                                   std::span<double> out) {
  const size_t bins = out.size() / 2 + 1;
  RAILOPT_CHECK(out.size() >= 2 && workspace->size() == bins && coefficients.size() <= bins,
                "coefficients must have at most samples / 2 + 1 values");
  std::complex<double>* y = workspace->data();
  std::copy(coefficients.begin(), coefficients.end(), y);
  std::fill(y + coefficients.size(), y + bins, std::complex<double>(0.0, 0.0));
  if (out.size() % 2 == 0) {
    // As CoefficientsToTimeHistory: the Nyquist term is real, with the power of Y.
    y[bins - 1] = std::abs(y[bins - 1]) * (y[bins - 1].real() < 0.0 ? -1.0 : 1.0);
  }
  RealFft::Get(static_cast<int>(out.size()))->InverseInto(workspace->span(), out);
}

std::vector<double> SynthesizeFromPsd(const ride::Spectrum& psd, const SynthesisOptions& options) {
  const std::vector<std::complex<double>> y = SynthesisCoefficients(psd, options);
  return CoefficientsToTimeHistory(y, options.samples);
}

void AddWhiteNoise(std::span<double> x, double sample_rate_hz, double psd, std::uint64_t seed) {
  RAILOPT_CHECK(sample_rate_hz > 0.0 && psd >= 0.0, "AddWhiteNoise: fs > 0 and psd >= 0");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, std::sqrt(psd * sample_rate_hz / 2.0));
  for (double& v : x) v += normal(rng);
}

}  // namespace railopt::signal
