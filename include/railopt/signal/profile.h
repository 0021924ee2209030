// Wheel/rail profile data (thesis Figures 2.3.1-2.3.2) to the effective conicity
// (eq 2.3.1) and the contact-angle linearization constant (eq 2.3.2).
//
//   eq 2.3.1   lambda  = (r_L - r_R) / (2 y_w)
//   eq 2.3.2   Delta_1 = a (delta_L - delta_R) / (2 y_w)
// y_w: lateral wheelset displacement, positive towards the LEFT rail (then the left
// wheel rolls on a larger radius, r_L > r_R, for a positive conicity); r_L, r_R:
// rolling radii; delta_L, delta_R: contact angles (rad); a: half the track gauge
// (Table 2.4.1: 2.35 ft). Both are dimensionless. The thesis took lambda at the two
// extremes of the tread and averaged them (0.025); this code fits the slope of the
// difference against y_w by least squares over a chosen tread range (every point,
// less sensitive to profilometer noise), and reports the thesis' two-extremes
// average beside it. See docs/signal.md "Conicity".
//
// File convention: header columns (any order after the first, units after the last
// '_', lengths converted to inches, angles in rad or deg):
//   wheelset_displacement_in                                  (first, required)
//   rolling_radius_left_in, rolling_radius_right_in          (both) or
//   rolling_radius_difference_in                              (r_L - r_R)
//   contact_angle_left_rad, contact_angle_right_rad           (both, optional) or
//   contact_angle_difference_rad                              (delta_L - delta_R, optional)
// The displacement must be strictly increasing.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace railopt::signal {

struct WheelRailProfile {
  std::string source;
  std::vector<int> lines;                            // 1-based file line of each point
  std::vector<double> wheelset_displacement_in;      // y_w, in, strictly increasing
  std::vector<double> rolling_radius_difference_in;  // r_L - r_R, in
  std::vector<double> contact_angle_difference_rad;  // delta_L - delta_R, rad; empty if absent
};

// Throws CsvError naming file, line and column for: a missing or unknown column,
// a length column in a non-length unit, an angle column not in rad/deg, a left
// column without its right one (or both a pair and a difference), displacement
// not strictly increasing, fewer than 2 points, and what ParseCsvTable rejects.
WheelRailProfile ParseProfileCsv(std::string_view text, const std::string& file);
WheelRailProfile ReadProfileCsv(const std::string& path);

// The tread range the linearization is fitted over, in: lower_in <= y_w <= upper_in.
struct TreadRange {
  // Default +-0.25 in: well inside the tread region of Figure 2.3.1, where the
  // radii "change linearly"; beyond about 0.46 in the flange root raises the
  // conicity "drastically" (sec 2.3).
  double lower_in = -0.25;
  double upper_in = 0.25;
  // Fit an offset c as well (difference = slope y_w + c): a profile measured with
  // an offset or slight asymmetry does not bias the slope. false: through the
  // origin, as eq 2.3.1 is written.
  bool fit_intercept = true;
  bool IsValid(std::string* error) const;
};

// A linearization over a tread range.
struct LinearizationFit {
  double value = 0.0;         // lambda (eq 2.3.1) or Delta_1 (eq 2.3.2), dimensionless
  double std_error = 0.0;     // standard error of value from the fit residuals
  double intercept = 0.0;     // c of the difference, in (radii) or rad (angles)
  double residual_rms = 0.0;  // rms misfit of the difference, in or rad
  // The thesis' estimate: the mean of the pointwise eq 2.3.1/2.3.2 values at the
  // points nearest the two range ends (each y_w != 0).
  double two_extremes = 0.0;
  int points = 0;  // points inside the range
};

// Effective conicity lambda (eq 2.3.1) over `range`. Throws UserError naming the
// profile's file when fewer than 2 points (3 with the intercept) lie in the range.
LinearizationFit EffectiveConicity(const WheelRailProfile& profile, const TreadRange& range = {});

// Contact-angle constant Delta_1 (eq 2.3.2) over `range`, with half_gauge_in = a
// (> 0, in; the thesis' 2.35 ft is 28.2 in). Throws UserError when the profile has
// no contact angles or the range too few points.
LinearizationFit ContactAngleConstant(const WheelRailProfile& profile, double half_gauge_in,
                                      const TreadRange& range = {});

}  // namespace railopt::signal
