#include "track_excitation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>

#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/signal/synthesis.h>

namespace railopt::vehicle {
namespace {

using Complex = std::complex<double>;
using units::kTwoPi;

// The temporal PSD (in^2/Hz) of alignment (0) or cross-level (1) on the record's
// bins k / T, k = 1..n/2 up to f_max (the synthesis takes it as zero beyond):
// given on exactly the bins, so the synthesis' linear interpolation is exact.
ride::Spectrum BinSpectrum(const track::TrackInput& track, double speed, long n, double interval,
                           double f_max, int which) {
  ride::Spectrum s;
  const double df = 1.0 / (static_cast<double>(n) * interval);
  for (long k = 1; k <= n / 2 && static_cast<double>(k) * df <= f_max; ++k) {
    const double f = static_cast<double>(k) * df;
    double alignment = 0.0, crosslevel = 0.0;
    track.TemporalPsd(f, speed, &alignment, &crosslevel);
    s.frequency_hz.push_back(f);
    s.psd.push_back(which == 0 ? alignment : crosslevel);
  }
  return s;
}

std::vector<Complex> Realization(const ride::Spectrum& psd, long n, double interval, double f_max,
                                 std::uint64_t seed) {
  signal::SynthesisOptions o;
  o.sample_rate_hz = 1.0 / interval;
  o.samples = static_cast<int>(n);
  o.seed = seed;
  o.method = signal::SynthesisMethod::kGaussian;
  o.max_frequency_hz = f_max;
  return signal::SynthesisCoefficients(psd, o);
}

// (a + ib)(c + id) without the C99 Annex G checks of std::complex's
// operator*, which the compiler would otherwise call out of line.
inline Complex Multiply(Complex x, Complex y) {
  return {x.real() * y.real() - x.imag() * y.imag(), x.real() * y.imag() + x.imag() * y.real()};
}

// The delayed inputs' Fourier coefficients, u_i(t - tau_j) for i over
// [u_a1..u_a4, u_c1..u_c4]: exp(-j w_k tau_j) by recurrence in k (its rounding
// grows as k eps, 1e-11 at 1e5 bins).
std::array<std::vector<Complex>, kTrackInputs> DelayedInputs(const std::vector<Complex>& a,
                                                             const std::vector<Complex>& c,
                                                             const std::array<double, 4>& delay,
                                                             double df, size_t used) {
  std::array<std::vector<Complex>, kTrackInputs> u;
  for (int j = 0; j < 4; ++j) {
    const Complex step = std::polar(1.0, -kTwoPi * df * delay[j]);
    Complex phase = 1.0;
    u[j].assign(used, 0.0);
    u[4 + j].assign(used, 0.0);
    for (size_t k = 0; k < used; ++k) {
      u[j][k] = Multiply(phase, a[k]);
      u[4 + j][k] = Multiply(phase, c[k]);
      phase = Multiply(phase, step);
    }
  }
  return u;
}

// The coefficients of sum_i (r0_i u_i + r1_i u_i' + r2_i u_i'') for input rows
// r0..r2 on the `used` bins: at w_k, the factor r0_i - w^2 r2_i + j w r1_i.
std::vector<Complex> Combine(const std::array<Eigen::Matrix<double, 1, kTrackInputs>, 3>& rows,
                             const std::array<std::vector<Complex>, kTrackInputs>& u, double df,
                             size_t used) {
  std::vector<Complex> y(used, 0.0);
  for (int i = 0; i < kTrackInputs; ++i) {
    const double r0 = rows[0](i), r1 = rows[1](i), r2 = rows[2](i);
    if (r0 == 0.0 && r1 == 0.0 && r2 == 0.0) continue;
    const std::vector<Complex>& ui = u[i];
    for (size_t k = 0; k < used; ++k) {
      const double w = kTwoPi * df * static_cast<double>(k);
      y[k] += Multiply(Complex(r0 - w * w * r2, w * r1), ui[k]);
    }
  }
  return y;
}

}  // namespace

bool TrackExcitationOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) return fail("duration must be > 0 s");
  if (!(interval_s > 0.0) || interval_s > duration_s / 4.0)
    return fail("sample interval must be > 0 and at most a quarter of the duration");
  if (!(f_max_hz > 0.0)) return fail("f_max must be > 0 Hz");
  if (!(ramp_s >= 0.0) || ramp_s > duration_s) return fail("ramp must be in [0, duration]");
  if (duration_s / interval_s > 2.0e8) return fail("more than 2e8 track samples");
  return true;
}

TrackExcitation::TrackExcitation(const LateralMatrices& m, const track::TrackInput& track,
                                 const TrackExcitationOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw UserError("track excitation: " + why);
  samples_ = std::lround(o.duration_s / o.interval_s);
  seed_ = o.seed;
  interval_s_ = o.interval_s;
  const long n = samples_;
  const double df = 1.0 / (static_cast<double>(n) * o.interval_s);
  const auto a = Realization(BinSpectrum(track, m.speed, n, o.interval_s, o.f_max_hz, 0), n,
                             o.interval_s, o.f_max_hz, o.seed);
  // The cross-level's seed: a fixed odd offset (the golden-ratio constant), so
  // the two realizations are independent for every seed.
  const auto c = Realization(BinSpectrum(track, m.speed, n, o.interval_s, o.f_max_hz, 1), n,
                             o.interval_s, o.f_max_hz, o.seed + 0x9E3779B97F4A7C15ULL);
  for (int dof = 0; dof < kDof; ++dof)
    if (!m.BK.row(dof).isZero(0.0) || !m.BC.row(dof).isZero(0.0) || !m.BM.row(dof).isZero(0.0))
      force_dofs_.push_back(dof);
  // The coefficients vanish above f_max: only the bins below it are formed.
  const size_t used = std::min(a.size(), static_cast<size_t>(o.f_max_hz / df) + 2);
  const auto u = DelayedInputs(a, c, m.delay_s, df, used);
  // Each signal's coefficients go through one workspace straight into its
  // place: no buffer is allocated per signal (their page faults cost more than
  // the transforms).
  stride_ = (static_cast<size_t>(n) + 7) / 8 * 8;  // 64 bytes: the FFT's alignment
  signals_ = signal::FftBuffer<double>(stride_ * (kFirstForce + force_dofs_.size()));
  signal::FftBuffer<Complex> workspace(a.size());
  auto transform = [&](std::span<const Complex> coefficients, size_t into) {
    signal::CoefficientsToTimeHistoryInto(coefficients, &workspace, SignalSpan(into));
  };
  const Eigen::Matrix<double, 1, kTrackInputs> zero =
      Eigen::Matrix<double, 1, kTrackInputs>::Zero();
  for (size_t j = 0; j < force_dofs_.size(); ++j) {
    const int dof = force_dofs_[j];
    transform(Combine({m.BK.row(dof), m.BC.row(dof), m.BM.row(dof)}, u, df, used), kFirstForce + j);
  }
  for (int k = 0; k < 2; ++k) {
    const Eigen::Matrix<double, 1, kTrackInputs> row = m.stroke_u[k].transpose();
    transform(Combine({row, zero, zero}, u, df, used), kStroke + static_cast<size_t>(k));
    transform(Combine({zero, row, zero}, u, df, used), kStrokeRate + static_cast<size_t>(k));
  }
  transform(a, kAlignment);
  transform(c, kCrosslevel);
  FadeIn(o.ramp_s, o.interval_s);
}

void TrackExcitation::FadeIn(double ramp_s, double interval_s) {
  if (!(ramp_s > 0.0)) return;
  const long end = std::min(samples_, std::lround(ramp_s / interval_s));
  const size_t count = kFirstForce + force_dofs_.size();
  for (long i = 0; i < end; ++i) {
    const double x = static_cast<double>(i) / static_cast<double>(end);
    const double fade = 0.5 * (1.0 - std::cos(0.5 * kTwoPi * x));
    for (size_t s = 0; s < count; ++s) Signal(s)[static_cast<size_t>(i)] *= fade;
  }
}

}  // namespace railopt::vehicle
