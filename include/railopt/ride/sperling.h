// Sperling's ride index W_z (Sperling 1941) with the smooth B(f) weighting
// (attributed to Sperling and Betzhold 1956) as given in Garg & Dukkipati,
// Dynamics of Railway Vehicle Systems, 1984, and Forstberg, Ride comfort and
// motion sickness in tilting trains, KTH 2000. Written for a spectrum;
// derivation in docs/ride-indices.md.
#pragma once

#include <railopt/ride/spectrum.h>

namespace railopt::ride {

enum class SperlingDirection { kLateral, kVertical };

// Frequency range of Sperling's experiments and of the index (Hz).
inline constexpr double kSperlingMinFrequencyHz = 0.5;
inline constexpr double kSperlingMaxFrequencyHz = 30.0;

// Sperling's comfort weighting B(f), dimensionless, for acceleration in cm/s^2:
// vertical B_s(f) = 0.588 sqrt((1.911 f^2 + (0.25 f^2)^2) /
//                  ((1 - 0.277 f^2)^2 + (1.563 f - 0.0368 f^3)^2)),
// lateral  B_w(f) = 1.25 B_s(f). f_hz >= 0 (checked).
double SperlingWeighting(SperlingDirection direction, double f_hz);

// W_z of a single sinusoid of peak amplitude amplitude_cm_s2 (cm/s^2) at f_hz:
// W_z = (a^3 B(f)^3)^(1/10) = (a B(f))^0.3.
double SperlingWzSine(double amplitude_cm_s2, double f_hz, SperlingDirection direction);

// W_z of a stationary random acceleration with one-sided spectrum accel_in_s2
// ((in/s^2)^2/Hz, railopt's internal unit). Spectral form used:
//   a_B^2 = integral over [0.5, 30] Hz of B(f)^2 S(f) df   (S in (cm/s^2)^2/Hz)
//   W_z   = (sqrt(2) a_B)^0.3
// i.e. the W_z of the sinusoid with the same B-weighted rms. For one sinusoid it
// equals the classic formula exactly; for a broadband spectrum it is independent
// of the frequency grid (Sperling's per-line sum of W_z^10 over an FFT is not).
double SperlingWz(const Spectrum& accel_in_s2, SperlingDirection direction);

}  // namespace railopt::ride
