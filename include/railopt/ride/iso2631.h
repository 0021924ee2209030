// ISO 2631 comfort criteria: the 1974/1978 exposure boundaries the thesis plots
// (Figure 3.4.1, compared with 1/3-octave band rms in Figures 3.4.4 and 3.4.8)
// and the frequency weightings of ISO 2631-1:1997 used by today's indices.
// Sources of every table and constant: docs/ride-indices.md.
#pragma once

#include <complex>
#include <vector>

#include <railopt/ride/spectrum.h>

namespace railopt::ride {

// ---------------------------------------------------------------------------
// ISO 2631-1974 (amended 1978): horizontal (x, y) boundaries.

enum class Iso1974Boundary {
  kReducedComfort,               // fatigue-decreased proficiency / 3.15 (-10 dB)
  kFatigueDecreasedProficiency,  // the tabulated boundary
  kExposureLimit,                // fatigue-decreased proficiency x 2 (+6 dB)
};

// Range over which the 1974 standard defines its boundaries.
inline constexpr double kIso1974MinFrequencyHz = 1.0;
inline constexpr double kIso1974MaxFrequencyHz = 80.0;
inline constexpr double kIso1974MinExposureHours = 1.0 / 60.0;  // 1 min
inline constexpr double kIso1974MaxExposureHours = 24.0;

// rms acceleration of the horizontal (x or y, e.g. lateral) boundary for a
// sinusoid or a 1/3-octave band centred at center_hz, for a daily exposure time
// of exposure_hours, in the INTERNAL unit in/s^2 (the standard is in m/s^2).
// Shape: flat from 1 to 2 Hz, proportional to frequency from 2 to 80 Hz; the
// 1-2 Hz level for the standard's nine exposure times (1 min ... 24 h) is its
// table, and exposure times in between are interpolated log-log (straight lines
// on the standard's exposure-time figure). center_hz: Hz, valid in
// [1, 80] (nominal 80 and an exact 10^(n/10) centre within 2 % of the range are
// accepted); exposure_hours: h, valid in [1/60, 24]. Outside: quiet NaN, so a
// caller plotting bands outside the standard's range sees "undefined", never an
// invented value.
double Iso2631_1974HorizontalLimit(double center_hz, double exposure_hours,
                                   Iso1974Boundary boundary);

// Largest ratio band.rms / boundary over the bands whose centre lies in the
// 1974 standard's range (others are skipped): > 1 means some band exceeds the
// boundary for that exposure time; 0 when no band is in range. Band rms in
// in/s^2 (as ThirdOctaveRms returns for an in/s^2 spectrum); exposure_hours as
// above (checked: must lie in [1/60, 24]).
double Iso2631_1974MaxBandRatio(const std::vector<BandRms>& bands, double exposure_hours,
                                Iso1974Boundary boundary);

// ---------------------------------------------------------------------------
// ISO 2631-1:1997 frequency weightings (Annex A analytic filters).

enum class Weighting {
  kWd,  // horizontal x, y (seated, standing, recumbent): comfort, health; EN 12299 lateral
  kWk,  // vertical z (seated, standing): ISO 2631-1 principal weighting
  kWb,  // vertical z for railway vehicles: EN 12299 / ISO 2631-4 (BS 6841 Wb)
  kWc,  // seat-back x (ISO 2631-1 additional weighting); EN 12299 N_VD
};

// |H(f)| of the weighting: band limiting (2nd-order Butterworth high pass at
// f1 and low pass at f2) x acceleration-velocity transition x upward step, the
// realisable filter of ISO 2631-1:1997 Annex A (Wb: EN 12299 Annex A / ISO
// 2631-4). Dimensionless; f_hz: Hz, >= 0 (checked); |H(0)| = 0.
double WeightingMagnitude(Weighting weighting, double f_hz);

// H(j 2 pi f) of the same analogue filter, magnitude and phase (the filter is
// causal: a time-domain realisation, signal/weighting_filter.h, needs the phase).
// |WeightingResponse| = WeightingMagnitude. f_hz: Hz, >= 0 (checked); H(0) = 0.
std::complex<double> WeightingResponse(Weighting weighting, double f_hz);

// Frequency-weighted rms sqrt(integral |W(f)|^2 psd(f) df) over the whole grid
// (the weighting's band limiting does the frequency restriction), with
// |W|^2 psd taken as linear between grid points. Spectrum and result in the
// same acceleration unit.
double WeightedRms(const Spectrum& spectrum, Weighting weighting);

// The spectrum multiplied by |W(f)|^2 on the same grid: the weighted PSD.
Spectrum WeightedSpectrum(const Spectrum& spectrum, Weighting weighting);

}  // namespace railopt::ride
