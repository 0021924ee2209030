// Track irregularity inputs of the lateral vehicle model (thesis section 3.4a):
// alignment and crosslevel spatial PSDs of the FRA analytic form (eqs 3.4.6,
// 3.4.7), a tabulated measured spatial PSD (as the ENSCO data of Figure 2.4.4),
// and the conversion of a spatial PSD to a temporal one at a forward speed.
//
// Convention (docs/track.md): every spatial PSD is ONE-SIDED in wavenumber
// Omega (rad per length), so that the mean square of the irregularity is
// integral_0^inf S(Omega) dOmega. Internally lengths are inches: S is in
// in^2/(rad/in) and Omega in rad/in; the thesis quotes in^2/(rad/ft) and rad/ft
// (S dOmega is invariant: 1 in^2/(rad/ft) = 12 in^2/(rad/in), and a roughness
// A of 1 in^2-rad/ft is 1/12 in^2-rad/in). Crosslevel is
// the difference of the two rail heights (in), so the wheelset roll it imposes
// is u_c / (2 a).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace railopt::track {

// Parameters of the FRA analytic PSDs (thesis eqs 3.4.6-3.4.7), internal units.
struct AnalyticTrackParameters {
  double roughness_alignment = 0.0;   // A_a, in^2-rad/in (> 0)
  double roughness_crosslevel = 0.0;  // A_v, in^2-rad/in (> 0)
  double break_wavenumber_c = 0.0;    // Omega_c, rad/in (> 0)
  double break_wavenumber_s = 0.0;    // Omega_s, rad/in (> 0)
};

// FRA track classes 1-6 (class 6 is the thesis' section 3.4a set). Throws
// UserError for a class outside 1..6. Values and their source: docs/track.md.
AnalyticTrackParameters FraClass(int track_class);

// Alignment PSD, eq 3.4.6: A_a Oc^2 / (O^2 (O^2 + Oc^2)); in^2/(rad/in).
// omega_rad_per_in > 0.
double AlignmentPsd(const AnalyticTrackParameters& p, double omega_rad_per_in);
// Crosslevel PSD, eq 3.4.7 with its factor 4: 4 A_v Oc^2 / ((O^2+Oc^2)(O^2+Os^2)).
double CrosslevelPsd(const AnalyticTrackParameters& p, double omega_rad_per_in);

// A measured spatial PSD tabulated against wavenumber, log-log interpolated
// between points and extrapolated with the slope of the end segments.
class TabulatedSpatialPsd {
 public:
  // Parses CSV text with a header line naming the columns and one row per
  // wavenumber: wavenumber column `wavenumber_rad_per_ft` (or
  // `wavelength_ft`), then `alignment_in2_per_rad_per_ft` and
  // `crosslevel_in2_per_rad_per_ft`. Lines starting with '#' are comments.
  // `file` labels the errors. Throws UserError (key track.file) naming file,
  // line and column for any bad cell, a non-increasing wavenumber, a
  // non-positive PSD, a missing column or < 2 rows.
  static TabulatedSpatialPsd ParseCsv(std::string_view text, const std::string& file);
  // Reads the file at `path` and parses it (UserError if it cannot be opened).
  static TabulatedSpatialPsd FromCsv(const std::string& path);
  // Table in internal units (rad/in, in^2/(rad/in)); wavenumbers strictly increasing, PSD > 0.
  TabulatedSpatialPsd(std::vector<double> omega_rad_per_in, std::vector<double> alignment,
                      std::vector<double> crosslevel);

  double Alignment(double omega_rad_per_in) const;
  double Crosslevel(double omega_rad_per_in) const;
  const std::vector<double>& omega() const { return omega_; }

 private:
  static double Interpolate(const std::vector<double>& log_omega,
                            const std::vector<double>& log_psd, double omega);
  std::vector<double> omega_;
  std::vector<double> log_omega_, log_alignment_, log_crosslevel_;
};

// One-sided temporal PSD per Hz of an irregularity passed at speed v:
// S_f(f) = S(Omega) * dOmega/df with Omega = 2 pi f / v, dOmega/df = 2 pi / v.
// spatial_psd in in^2/(rad/in), speed in in/s (> 0); result in in^2/Hz.
inline double TemporalPsdPerHz(double spatial_psd, double speed_in_per_s) {
  return spatial_psd * 6.283185307179586 / speed_in_per_s;
}
// Wavenumber (rad/in) seen at frequency f (Hz) and speed v (in/s).
inline double WavenumberAt(double frequency_hz, double speed_in_per_s) {
  return 6.283185307179586 * frequency_hz / speed_in_per_s;
}

// Track input to the vehicle: alignment and crosslevel temporal PSDs (in^2/Hz)
// at a speed, from the analytic class model or a measured table, times a
// roughness factor `scale` on both PSDs. Inputs are uncorrelated (thesis 3.4a).
class TrackInput {
 public:
  TrackInput(AnalyticTrackParameters analytic, double scale);
  TrackInput(TabulatedSpatialPsd table, double scale);
  // Temporal PSDs (in^2/Hz) at frequency f > 0 and speed v > 0 (in/s).
  void TemporalPsd(double frequency_hz, double speed_in_per_s, double* alignment,
                   double* crosslevel) const;
  // The wheel's contact patch averages the rail over a few centimetres, so a
  // track PSD fitted to surveyed wavelengths is not extrapolated below about
  // 1 m. With a positive min_wavelength_in both PSDs carry the second-order
  // low-pass |H|^2 = 1 / (1 + (Omega / Omega_c)^4), Omega_c = 2 pi /
  // min_wavelength (half power at that wavelength); 0 (the default) leaves
  // them as the class defines them. >= 0.
  void SetMinWavelength(double min_wavelength_in) { min_wavelength_in_ = min_wavelength_in; }
  // |H|^2 of the contact-patch filter at wavenumber omega (rad/in).
  double ContactPatchGain(double omega_rad_per_in) const;

 private:
  bool tabulated_ = false;
  AnalyticTrackParameters analytic_;
  std::vector<TabulatedSpatialPsd> table_;  // 0 or 1 element
  double scale_ = 1.0;
  double min_wavelength_in_ = 0.0;
};

}  // namespace railopt::track
