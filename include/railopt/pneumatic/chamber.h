// Actuator chambers: pressure dynamics (eq 4.4.8) and the geometry of the two
// actuator kinds - an airspring pair (eqs 4.5.6-4.5.7) and a pneumatic cylinder.
//
// Units: in, in^2, in^3, psia, degR, s, lbf/s (weight flow).
#pragma once

#include <string>

namespace railopt::pneumatic {

// Eq 4.4.8, polytropic chamber:  dP/dt = n/V ( (R T/g) W - P dV/dt ),
// n in [1, 1.4]: 1 isothermal (eq 4.4.5), 1.4 = k adiabatic (eq 4.4.7).
//   gas_head = R T / g (in; "H" of the FORTRAN), w = net weight flow into the
//   chamber (lbf/s), volume V > 0 (in^3), volume_rate dV/dt (in^3/s).
inline double ChamberPressureRate(double n, double gas_head, double pressure, double volume,
                                  double w, double volume_rate) {
  return n / volume * (gas_head * w - pressure * volume_rate);
}

// Mass of gas in a chamber (lbf-s^2/in), m = P V / (R T) (eq 4.4.4): conserved by a
// closed isothermal chamber; a closed adiabatic one keeps P V^n instead.
inline double ChamberMass(double pressure, double volume, double R, double temperature) {
  return pressure * volume / (R * temperature);
}

enum class ActuatorKind { kAirspring, kCylinder };

// Double-acting actuator, chambers "a" and "b". Positive stroke y = carbody minus
// truck displacement enlarges chamber a and shrinks chamber b (AIRMASS.FOR:
// Va = Vo + y Avo); the force F = Pa Apa - Pb Apb (eq 4.4.1) acts on the carbody.
struct ActuatorGeometry {
  ActuatorKind kind = ActuatorKind::kAirspring;
  // Airspring pair (Table 4.5.1, Firestone 224 at 5 in height):
  double nominal_volume = 150.0;  // Vo, in^3 per chamber at zero stroke, > 0
  double volume_gain = 27.3;      // Avo = dV/dy, in^2 (eq 4.5.7)
  double nominal_area = 25.7;     // Apo, in^2 (eq 4.5.6)
  double area_gain = -3.9;        // Cap = dAp/dy, in (eq 4.5.6); b has -Cap
  // Both kinds: extra volume per chamber (lines, fittings, clearance), in^3 >= 0.
  double dead_volume = 0.0;
  // Cylinder: constant bore area (in^2 > 0) and the stroke from centre to end
  // (in > 0); V = dead volume + area (half_stroke +- y), exact (section 4.5b).
  double cylinder_area = 25.0;
  double cylinder_half_stroke = 1.5;

  bool IsValid(std::string* error) const;

  // Linearised form shared by both kinds: V = v0 + avo y, Ap = apo + cap y (a side).
  double v0() const;
  double avo() const;
  double apo() const;
  double cap() const;
};

// Areas, volumes and force of an actuator at one stroke.
struct ActuatorState {
  double area_a, area_b;      // in^2
  double volume_a, volume_b;  // in^3
};

// Precomputed linear coefficients of a geometry (hot path: no branches on kind).
class Actuator {
 public:
  explicit Actuator(const ActuatorGeometry& geometry);
  ActuatorState At(double stroke) const {
    return {apo_ + cap_ * stroke, apo_ - cap_ * stroke, v0_ + avo_ * stroke, v0_ - avo_ * stroke};
  }
  // eq 4.4.1
  static double Force(const ActuatorState& s, double pa, double pb) {
    return pa * s.area_a - pb * s.area_b;
  }
  // Largest |stroke| at which both chamber volumes stay positive, in.
  double StrokeLimit() const { return avo_ > 0.0 ? v0_ / avo_ : 1.0e300; }
  double v0() const { return v0_; }
  double avo() const { return avo_; }
  double apo() const { return apo_; }
  double cap() const { return cap_; }

 private:
  double v0_, avo_, apo_, cap_;
};

}  // namespace railopt::pneumatic
