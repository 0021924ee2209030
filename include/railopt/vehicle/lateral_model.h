// The linear 15-DOF lateral model of thesis Appendix A (four wheelsets with
// lateral and yaw, two trucks with lateral and yaw, a carbody with lateral, yaw
// and roll), derived element by element from the physics so that the OCR
// errors of the printed equations cannot enter (docs/vehicle.md lists every
// correction). Everything here is in the internal in-lbf-s system.
//
//   M x'' + C x' + K x = BK u + BC u' + BM u'' + D f0            (eq 3.4.2)
//
// x: the 15 states in Appendix B order; u: the track inputs at the four
// wheelsets, [u_a1..u_a4, u_c1..u_c4] (alignment, crosslevel = rail height
// difference), u_aj(t) = u_a(t - tau_j); f0 = [f1, f2, tau1, tau2]: total
// actuator force on each truck (reacted by the carbody at secondary level) and
// actuator torque between each truck and the carbody.
#pragma once

#include <array>
#include <string>

#include <Eigen/Dense>

namespace railopt::vehicle {

inline constexpr int kDof = 15;
inline constexpr int kTrackInputs = 8;  // u_a1..4, u_c1..4
inline constexpr int kChannels = 4;     // f1, f2, tau1, tau2

// State indices (Appendix B order).
enum Dof : int {
  kYw1 = 0,
  kPsiW1,
  kYw2,
  kPsiW2,
  kYt1,
  kPsiT1,
  kYw3,
  kPsiW3,
  kYw4,
  kPsiW4,
  kYt2,
  kPsiT2,
  kYc,
  kPsiC,
  kPhiC
};
const char* DofName(int dof);         // symbol: "psi_c"
const char* DofDescription(int dof);  // words: "carbody yaw"

using Mat15 = Eigen::Matrix<double, kDof, kDof>;
using Vec15 = Eigen::Matrix<double, kDof, 1>;
using Vec8 = Eigen::Matrix<double, kTrackInputs, 1>;

// Every parameter of Table 2.4.1 / 3.4.1, internal units (in, lbf, s, rad;
// mass lbf-s^2/in, inertia lbf-s^2-in). Symbols as in the thesis.
struct VehicleParameters {
  // Wheel-rail.
  double a11 = 0.05;        // wheelset roll coefficient (roll = a11 y / a), > 0 ... >= 0
  double delta0 = 0.05;     // centred contact angle delta_o, >= 0
  double delta = 0.0;       // contact angle difference Delta, >= 0
  double f11 = 2.12e6;      // lateral creep coefficient, lbf, > 0
  double f12 = 17500 * 12;  // lateral/spin creep coefficient, lbf-in, >= 0
  double f22 = 160 * 144;   // spin creep coefficient, lbf-in^2, >= 0
  double f33 = 2.30e6;      // longitudinal creep coefficient, lbf, > 0
  // Wheelset.
  double a = 2.35 * 12;    // half gauge, in, > 0
  double n_load = 26100;   // load per wheelset N, lbf, >= 0
  double conicity = 0.05;  // lambda, > 0
  double mw = 106.8 / 12;  // wheelset mass, lbf-s^2/in, > 0
  double iwx = 500 * 12;   // wheelset roll inertia (unused, roll is kinematic), > 0
  double iwy = 100 * 12;   // wheelset pitch (spin) inertia, lbf-s^2-in, >= 0
  double iwz = 500 * 12;   // wheelset yaw inertia, > 0
  double r0 = 1.5 * 12;    // centred rolling radius, in, > 0
  // Truck.
  double dp = 1.9 * 12;    // half lateral spacing of primary springs, in
  double b = 4.25 * 12;    // half wheelbase, in, > 0
  double htp = 0.35 * 12;  // truck cg to primary lateral springs (below), in
  double hts = 1.33 * 12;  // truck cg to secondary lateral springs (above), in
  double itz = 2108 * 12;  // truck yaw inertia, > 0
  double mt = 212.0 / 12;  // truck mass, > 0
  // Carbody.
  double ds = 3.75 * 12;      // half secondary vertical spring spacing, in
  double hcs = 3.1 * 12;      // carbody cg to secondary lateral springs (below), in
  double ls = 30 * 12;        // half truck-centre spacing, in, > 0
  double w = 77433;           // carbody weight, lbf, >= 0
  double icz = 1.483e6 * 12;  // carbody yaw inertia, > 0
  double icx = 64193 * 12;    // carbody roll inertia, > 0
  double mc = 2405.0 / 12;    // carbody mass, > 0
  // Primary suspension (per spring; 4 per truck).
  double kpy = 200000.0 / 12, kpx = 380000.0 / 12;  // lbf/in, >= 0
  double cpy = 800.0 / 12, cpx = 1520.0 / 12;       // lbf-s/in, >= 0
  // Secondary suspension (2 per truck; yaw 1 per truck).
  double ksy = 15000.0 / 12, kz = 19000.0 / 12;  // lbf/in
  double kspsi = 1.0e6 * 12;                     // lbf-in/rad
  double csy = 1200.0 / 12, csz = 1700.0 / 12;   // lbf-s/in
  double cspsi = 4000.0 * 12;                    // lbf-in-s/rad
  // Passenger points (front at +x, rear at -x) for ride quality; z measured
  // DOWNWARD from the carbody cg (the sense of h_cs; docs/vehicle.md).
  double passenger_x = 30 * 12;    // in
  double passenger_z = 3.75 * 12;  // in

  // False and a message naming the first bad field otherwise.
  bool IsValid(std::string* error) const;
};

// Switches that reproduce printed-thesis variants, for the pitfall
// verification only (docs/vehicle.md); the defaults are the physics.
struct ModelOptions {
  // Apply the roll-rate creep r0 a11 / a (which the printed alignment input
  // carries) to the wheelset states too (lateral f11 and yaw f12 rows).
  bool roll_rate_creep_on_states = true;
  // Use the printed (action-reaction violating) sign of the h_ts truck-roll
  // term in the truck lateral rows.
  bool printed_truck_hts_sign = false;
  bool IsValid(std::string* error) const;
};

// Assembled matrices at one forward speed.
struct LateralMatrices {
  Mat15 M, C, K;
  // The speed dependence of C: C = c_fixed + c_inv_v / speed + c_v * speed
  // (creep damping ~ 1/v, gyroscopic coupling ~ v; M and K do not depend on v).
  Mat15 c_fixed, c_inv_v, c_v;
  Eigen::Matrix<double, kDof, kTrackInputs> BK, BC, BM;
  Eigen::Matrix<double, kDof, kChannels> D;  // active-force distribution (Appendix B)
  std::array<double, 4> delay_s{};           // tau_j = 0, 2b/v, 2 l_s/v, 2 (l_s+b)/v
  // Secondary lateral stroke at truck k (carbody minus truck at secondary
  // level): stroke_k = stroke_x[k].x + stroke_u[k].u (in).
  std::array<Vec15, 2> stroke_x;
  std::array<Vec8, 2> stroke_u;
  // Carbody points: local accelerometer (over each truck at secondary level)
  // and passenger points, as rows acting on x'' (a point's lateral motion).
  std::array<Vec15, 2> accelerometer;  // y_c +- l_s psi_c + h_cs phi_c
  std::array<Vec15, 2> passenger;      // y_c +- x psi_c + z phi_c
  double speed = 0.0;                  // in/s
};

// speed > 0 in/s. Parameters must be valid (checked).
LateralMatrices AssembleLateral(const VehicleParameters& p, double speed_in_per_s,
                                const ModelOptions& options = {});

}  // namespace railopt::vehicle
