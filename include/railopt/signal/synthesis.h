// Gaussian time histories with a given one-sided PSD: the synthetic ride tests
// of the identification (a PSD -> time history -> Welch round trip).
//
// Frequency-domain synthesis on n samples at fs (docs/signal.md "Synthesis"): on the
// bins f_k = k fs / n, k = 1..n/2, the Fourier coefficient Y_k of a realization is
//   kGaussian:    Y_k = sqrt(S(f_k) df) / 2 (a_k + i b_k),  a_k, b_k ~ N(0, 1)
//   kRandomPhase: Y_k = sqrt(2 S(f_k) df) / 2 exp(i phi_k), phi_k ~ U[0, 2 pi)
// (df = fs / n; the Nyquist bin, real, gets half the power; Y_0 = 0: zero mean), and
// x_t = sum_k Y_k exp(2 pi i k t / n) (RealFft::Inverse). Then E[x^2] = sum_k S(f_k)
// df in both methods. kGaussian is an exactly Gaussian, stationary (periodic)
// process, so a Welch estimate of it scatters as chi-square with the Welch EDOF;
// kRandomPhase (Shinozuka's method) has the exact target power in every bin, so
// its estimates scatter less than a Gaussian process would and confidence-band
// coverage would be wrong: use it for deterministic-amplitude checks only.
// S between the given grid points is linear in f, and 0 outside the grid.
// Reproducible: the same seed gives the same realization (std::mt19937_64; the
// normal/uniform transforms are those of the standard library, fixed for a given
// library version).
#pragma once

#include <complex>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <railopt/ride/spectrum.h>
#include <railopt/signal/fft.h>

namespace railopt::signal {

enum class SynthesisMethod { kGaussian, kRandomPhase };

struct SynthesisOptions {
  double sample_rate_hz = 200.0;  // fs, Hz (> 0)
  int samples = 1 << 15;          // n (>= 4), the length of the realization
  std::uint64_t seed = 1;         // seed of the realization
  SynthesisMethod method = SynthesisMethod::kGaussian;
  // Bins above this frequency (Hz) are left zero and draw no random numbers,
  // for a PSD that vanishes there (a band-limited input). The bins below are
  // drawn in the same order as without the limit: the same realization.
  // +inf (the default) draws every bin.
  double max_frequency_hz = std::numeric_limits<double>::infinity();
  bool IsValid(std::string* error) const;
};

// The one-sided PSD S(f) evaluated as the synthesis does (linear inside the grid,
// 0 outside), unit^2/Hz. The spectrum must be valid (ride::IsValid; checked).
double InterpolatePsd(const ride::Spectrum& psd, double frequency_hz);

// The Fourier coefficients Y_0..Y_{n/2} of one realization (see above). Throws
// UserError when the options or the spectrum are invalid.
std::vector<std::complex<double>> SynthesisCoefficients(const ride::Spectrum& psd,
                                                        const SynthesisOptions& options);

// The time history of coefficients Y (size n/2 + 1) multiplied bin by bin by
// transfer[k] (empty: 1), for the response y = H x of a linear system to the
// realization x (periodic, so there is no start-up transient). n is the length.
std::vector<double> CoefficientsToTimeHistory(std::span<const std::complex<double>> coefficients,
                                              int samples,
                                              std::span<const std::complex<double>> transfer = {});

// CoefficientsToTimeHistory without a transfer and without copies: the first
// coefficients.size() <= n/2 + 1 coefficients (the rest zero) into `out` (n
// values), through `workspace` (n/2 + 1 values, overwritten). Bit-identical.
void CoefficientsToTimeHistoryInto(std::span<const std::complex<double>> coefficients,
                                   FftBuffer<std::complex<double>>* workspace,
                                   std::span<double> out);

// One realization x_t, t = 0..n-1, in the unit of the PSD's square root.
std::vector<double> SynthesizeFromPsd(const ride::Spectrum& psd, const SynthesisOptions& options);

// Adds white Gaussian noise of one-sided density `psd` (unit^2/Hz, flat from 0 to
// Nyquist, so of variance psd fs / 2) to the samples x taken at sample_rate_hz:
// the sensor noise of a simulated ride test. psd >= 0, sample_rate_hz > 0
// (checked). Seeded as above.
void AddWhiteNoise(std::span<double> x, double sample_rate_hz, double psd, std::uint64_t seed);

}  // namespace railopt::signal
