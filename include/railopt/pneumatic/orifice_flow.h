// Compressible flow of air through an orifice (thesis section 4.4b).
//
// Units (internal system, core/units.h): area in^2, pressure psia, temperature
// degR, weight flow lbf/s (the thesis' "W"; numerically lbm/s at standard gravity).
#pragma once

#include <cmath>
#include <string>

namespace railopt::pneumatic {

// Properties of the gas (Table 4.5.1).
struct GasProperties {
  // Ratio of specific heats k, (1, 2]; 1.4 for air.
  double k = 1.4;
  // Gas constant R in in^2/s^2/degR, > 0. 2.47e5 is the value of section 4.4b that
  // reproduces c1 = 2.06 and c2 = 0.532 (Table 4.5.1 prints 2.4e5; docs/pneumatic.md).
  double R = 2.47e5;
  // Acceleration of gravity g in in/s^2, > 0: weight flow = g * mass flow.
  double g = 386.0;

  bool IsValid(std::string* error) const;
};

// Eqs 4.4.10-4.4.12:  W = c_d A c2 P_u / sqrt(T_u) f1(P_d/P_u), with
//   f1 = (c1/c2) r^(1/k) sqrt(1 - r^((k-1)/k))  for r > r_crit (subsonic), and
//   f1 = 1                                       for r <= r_crit (choked),
//   c1 = g sqrt(2k / (R (k-1))),  c2 = g sqrt(k/R (2/(k+1))^((k+1)/(k-1))),
//   r_crit = (2/(k+1))^(k/(k-1)) = 0.528 for air.
// The printed eq 4.4.11 lacks the square root; FLOW (appendices C-E) has it, and
// only with it is f1 continuous at r_crit and the c1, c2 values consistent.
// c1, c2 and r_crit are derived from k, R, g (the FORTRAN's literals 2.06, 0.532,
// 0.528 agree to 0.3 %). For k = 1.4 the exponents 5/7 and 2/7 use one pow().
class OrificeFlow {
 public:
  explicit OrificeFlow(const GasProperties& gas = GasProperties());

  // f1(r) of eq 4.4.11 for a pressure ratio r = P_d/P_u in [0, 1]: 1 when choked.
  double F1(double ratio) const;

  // Signed weight flow (lbf/s) through effective area `area` (c_d A, in^2 >= 0)
  // from the side at pressure p_from to the side at p_to (psia, > 0), with the
  // upstream stagnation temperature t_upstream (degR, > 0). Negative when p_to >
  // p_from (the flow reverses; the upstream side is then p_to), so the function is
  // odd in the exchange of p_from and p_to.
  double WeightFlow(double area, double p_from, double p_to, double t_upstream) const {
    return WeightFlowInvSqrtT(area, p_from, p_to, 1.0 / std::sqrt(t_upstream));
  }
  // The same with 1/sqrt(T_u) given (hot path: the temperature is constant).
  double WeightFlowInvSqrtT(double area, double p_from, double p_to,
                            double inv_sqrt_t_upstream) const;

  double c1() const { return c1_; }
  double c2() const { return c2_; }
  double critical_ratio() const { return critical_ratio_; }
  const GasProperties& gas() const { return gas_; }

 private:
  double SubsonicShape(double ratio) const;  // r^(1/k) sqrt(1 - r^((k-1)/k))

  GasProperties gas_;
  double c1_;
  double c2_;
  double critical_ratio_;
  bool air_;  // k == 1.4: fast exponents
  // r^(1/7) for k = 1.4: Taylor polynomial about r0 (degree 8, error < 4e-7 on
  // [r_crit, 1]) refined by one Newton step (error < 1e-12).
  // r^(1/7) on [r_crit, 1] as kSeventhRootPieces Taylor polynomials of degree 7,
  // one per equal piece about its centre: 3.6e-15 relative at worst, no Newton
  // step (a division on the flow's critical path).
  static constexpr int kSeventhRootPieces = 16;
  double seventh_root_inv_width_ = 0.0;
  double seventh_root_center_[kSeventhRootPieces] = {};
  double seventh_root_poly_[kSeventhRootPieces][8] = {};
  double SeventhRoot(double r) const;
};

// ISO 6358 form of the same orifice: sonic conductance C and critical ratio b.
//   W = g rho0 C P_u sqrt(T0/T_u)                            for r <= b
//   W = g rho0 C P_u sqrt(T0/T_u) sqrt(1 - ((r - b)/(1 - b))^2)  for r > b
// C in in^3/(s psi) (volume flow at the reference density per upstream psi), rho0
// the reference density (mass, lbf-s^2/in^4) at T0 (degR).
struct IsoValve {
  double sonic_conductance = 0.0;        // C, in^3/(s psi), >= 0
  double critical_ratio = 0.528;         // b, [0, 1)
  double reference_density = 0.0;        // rho0, lbf-s^2/in^4, > 0
  double reference_temperature = 530.0;  // T0, degR, > 0
};

// Signed weight flow (lbf/s) of an ISO 6358 orifice from p_from to p_to.
double IsoWeightFlow(const IsoValve& valve, double g, double p_from, double p_to,
                     double t_upstream);

// The sonic conductance of an ISO 6358 orifice whose choked flow equals that of
// eq 4.4.10 with effective area `area`:  C = area c2 / (g rho0 sqrt(T0)).
double SonicConductanceForArea(const OrificeFlow& flow, double area, double reference_density,
                               double reference_temperature);

// The hot path, inline so that a valve's two orifices overlap in the pipeline.
inline double OrificeFlow::SeventhRoot(double r) const {
  int piece = static_cast<int>((r - critical_ratio_) * seventh_root_inv_width_);
  piece = piece < 0 ? 0 : (piece >= kSeventhRootPieces ? kSeventhRootPieces - 1 : piece);
  const double x = r - seventh_root_center_[piece];
  const double* a = seventh_root_poly_[piece];
  // Estrin's scheme: short dependency chains.
  const double x2 = x * x, x4 = x2 * x2;
  const double p01 = a[0] + a[1] * x, p23 = a[2] + a[3] * x, p45 = a[4] + a[5] * x,
               p67 = a[6] + a[7] * x;
  return (p01 + p23 * x2) + (p45 + p67 * x2) * x4;
}

inline double OrificeFlow::SubsonicShape(double r) const {
  if (air_) {
    // 1/k = 5/7 and (k-1)/k = 2/7: one seventh root.
    const double q = SeventhRoot(r);
    const double q2 = q * q;
    const double q5 = q2 * q2 * q;
    const double rest = 1.0 - q2;
    return q5 * std::sqrt(rest > 0.0 ? rest : 0.0);
  }
  const double rest = 1.0 - std::pow(r, (gas_.k - 1.0) / gas_.k);
  return std::pow(r, 1.0 / gas_.k) * std::sqrt(rest > 0.0 ? rest : 0.0);
}

inline double OrificeFlow::WeightFlowInvSqrtT(double area, double p_from, double p_to,
                                              double inv_sqrt_t_upstream) const {
  if (area <= 0.0) return 0.0;
  double sign = 1.0;
  double pu = p_from;
  double pd = p_to;
  if (pd > pu) {  // reverse flow: the upstream side is p_to
    sign = -1.0;
    pu = p_to;
    pd = p_from;
  }
  const double r = pd / pu;
  const double scale = area * pu * inv_sqrt_t_upstream;
  if (r <= critical_ratio_) return sign * scale * c2_;  // eq 4.4.10 with f1 = 1
  // Equal pressures: exactly no flow (the polynomial root is 1 only to 4e-15).
  if (r >= 1.0) return 0.0;
  return sign * scale * c1_ * SubsonicShape(r);  // eq 4.4.10-4.4.11
}

}  // namespace railopt::pneumatic
