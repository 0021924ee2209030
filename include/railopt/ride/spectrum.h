// One-sided power spectral densities and their rms: the total rms of thesis
// section 3.4b ("square roots of the integrals of the entire acceleration
// spectral densities") and the 1/3-octave band rms compared with the ISO 2631
// curves in Figures 3.4.4 and 3.4.8.
#pragma once

#include <string>
#include <vector>

namespace railopt::ride {

// One-sided spectrum sampled on a strictly increasing, possibly non-uniform
// (e.g. log-spaced) frequency grid. psd[i] is the density at frequency_hz[i] in
// unit^2/Hz (for an acceleration in in/s^2: (in/s^2)^2/Hz). Between grid points
// the density is taken as linear in frequency (the trapezoid rule is then exact).
struct Spectrum {
  std::vector<double> frequency_hz;  // Hz, finite, >= 0, strictly increasing
  std::vector<double> psd;           // unit^2/Hz, finite, >= 0; same size
};

// True when the sizes agree, every frequency is finite, >= 0 and the grid
// strictly increasing, and every psd value is finite and >= 0. Otherwise false
// and, if error is not null, a message naming the first bad index.
bool IsValid(const Spectrum& spectrum, std::string* error);

// Mean square = integral of psd df over [f_lo_hz, f_hi_hz] clipped to the grid,
// by the trapezoid rule on the grid, with the partial intervals at the band
// edges integrated exactly (psd linearly interpolated inside an interval). The
// result is in unit^2. An empty intersection (or a grid of < 2 points) gives 0.
// The grid must be valid (internal invariant, checked); a psd value that is NaN
// or infinite propagates into the result so that a numerical failure upstream
// surfaces as a non-finite metric rather than an abort.
double MeanSquare(const Spectrum& spectrum, double f_lo_hz = 0.0, double f_hi_hz = 1e300);

// rms = sqrt(MeanSquare(spectrum, f_lo_hz, f_hi_hz)), in the unit of the spectrum.
double Rms(const Spectrum& spectrum, double f_lo_hz = 0.0, double f_hi_hz = 1e300);

// One 1/3-octave band.
struct BandRms {
  double center_hz;  // exact base-10 centre 10^(n/10), Hz
  double lower_hz;   // center * 10^(-1/20), Hz
  double upper_hz;   // center * 10^(+1/20), Hz
  double rms;        // rms inside [lower, upper] clipped to the grid, unit of the spectrum
};

// Preferred 1/3-octave bands of IEC 61260-1 (base 10): centres fc = 10^(n/10) Hz,
// edges fc * 10^(+-1/20), for every integer n whose centre lies in
// [first_center_hz, last_center_hz]. The limits may be given as nominal centres
// (0.63, 3.15, 80, ...): a centre within 2 % of a limit counts as inside (nominal
// and exact centres differ by at most 1 %, adjacent centres by 26 %). Bands
// that run past the grid are clipped to it (a band outside the grid has rms 0).
// Requires 0 < first_center_hz <= last_center_hz (checked). The bands are
// contiguous, so the sum of their mean squares is MeanSquare over
// [lower of the first, upper of the last].
std::vector<BandRms> ThirdOctaveRms(const Spectrum& spectrum, double first_center_hz,
                                    double last_center_hz);

// The nominal (preferred, rounded) centre frequency of IEC 61260-1 / ISO 266 for
// the band whose exact centre is nearest to center_hz: 0.8, 1, 1.25, 1.6, 2, 2.5,
// 3.15, 4, 5, 6.3, 8, 10, ... times a power of ten. For labels and tables.
// Requires center_hz > 0 (checked).
double NominalThirdOctaveCenterHz(double center_hz);

}  // namespace railopt::ride
