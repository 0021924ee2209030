#include <railopt/vehicle/lateral_model.h>

#include <cmath>

#include <railopt/core/error.h>

namespace railopt::vehicle {
namespace {

// One linear spring-damper element. Its deflection is
//   delta = g . x + gu . u
// (g and gu include the kinematic roll of the trucks, phi_t = average of the
// wheelset rolls a11 (y_w - u_a) / a + u_c / (2 a)), and it applies the
// generalized forces Q = -(k delta + c delta') h. h is g without the truck-roll
// part: a roll moment on a truck (or wheelset) is reacted by the wheel-rail
// normal forces, not by a lateral DOF, which is why the a11 couplings are the
// only non-symmetric part of the suspension matrices (docs/vehicle.md).
struct Element {
  Vec15 g = Vec15::Zero();
  Vec8 gu = Vec8::Zero();
  Vec15 h = Vec15::Zero();
};

void AddElement(const Element& e, double k, double c, LateralMatrices* m) {
  m->K.noalias() += k * e.h * e.g.transpose();
  m->C.noalias() += c * e.h * e.g.transpose();
  m->BK.noalias() -= k * e.h * e.gu.transpose();
  m->BC.noalias() -= c * e.h * e.gu.transpose();
}

// Lateral and yaw state of wheelset j (0..3), truck of wheelset j.
int WheelsetY(int j) { return j < 2 ? 2 * j : 2 * j + 2; }
int TruckOf(int j) { return j < 2 ? 0 : 1; }
int TruckY(int k) { return k == 0 ? kYt1 : kYt2; }

// Adds the truck roll phi_t(k) times `factor` to an element's deflection.
void AddTruckRoll(const VehicleParameters& p, int k, double factor, Element* e) {
  for (int j = 2 * k; j < 2 * k + 2; ++j) {
    e->g(WheelsetY(j)) += factor * p.a11 / (2.0 * p.a);
    e->gu(j) -= factor * p.a11 / (2.0 * p.a);
    e->gu(4 + j) += factor / (4.0 * p.a);
  }
}

}  // namespace

const char* DofName(int dof) {
  static const char* kNames[kDof] = {"y_w1",   "psi_w1", "y_w2",   "psi_w2", "y_t1",
                                     "psi_t1", "y_w3",   "psi_w3", "y_w4",   "psi_w4",
                                     "y_t2",   "psi_t2", "y_c",    "psi_c",  "phi_c"};
  RAILOPT_CHECK(dof >= 0 && dof < kDof, "dof index out of range");
  return kNames[dof];
}

const char* DofDescription(int dof) {
  static const char* kNames[kDof] = {"wheelset 1 lateral", "wheelset 1 yaw",  "wheelset 2 lateral",
                                     "wheelset 2 yaw",     "truck 1 lateral", "truck 1 yaw",
                                     "wheelset 3 lateral", "wheelset 3 yaw",  "wheelset 4 lateral",
                                     "wheelset 4 yaw",     "truck 2 lateral", "truck 2 yaw",
                                     "carbody lateral",    "carbody yaw",     "carbody roll"};
  RAILOPT_CHECK(dof >= 0 && dof < kDof, "dof index out of range");
  return kNames[dof];
}

bool VehicleParameters::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  const double positive[] = {f11, f33, a, conicity, mw, iwz, r0, b, itz, mt, ls, icz, icx, mc};
  for (double v : positive)
    if (!(v > 0.0) || !std::isfinite(v))
      return fail(
          "a mass, inertia, length or creep "
          "coefficient that must be > 0 is not");
  const double non_negative[] = {a11, delta0, delta, f12, f22,   n_load, iwx, iwy,
                                 dp,  htp,    hts,   ds,  hcs,   w,      kpy, kpx,
                                 cpy, cpx,    ksy,   kz,  kspsi, csy,    csz, cspsi};
  for (double v : non_negative)
    if (!(v >= 0.0) || !std::isfinite(v)) return fail("a parameter that must be >= 0 is not");
  if (!std::isfinite(passenger_x) || !std::isfinite(passenger_z))
    return fail("passenger point must be finite");
  return true;
}

bool ModelOptions::IsValid(std::string*) const { return true; }

namespace {

// Appendix A, rows 1-4 and 7-10: wheelset inertia and the wheel-rail forces.
void AddWheelsets(const VehicleParameters& p, double v, const ModelOptions& o,
                  LateralMatrices* matrices) {
  LateralMatrices& m = *matrices;
  const double a = p.a;
  const double rho = p.r0 * p.a11 / a;  // roll-rate creep factor r0 a11 / a
  const double gyro = v * p.iwy * p.a11 / (a * p.r0);

  for (int j = 0; j < 4; ++j) {
    const int y = WheelsetY(j), psi = y + 1, ua = j, uc = 4 + j;
    m.M(y, y) = p.mw;
    m.M(psi, psi) = p.iwz;
    // Lateral creep on the lateral creepage (y' + r0 phi_w')/v - psi, phi_w =
    // a11 (y - u_a)/a: the roll-rate part acts on y - u_a.
    const double roll_state = o.roll_rate_creep_on_states ? rho : 0.0;
    // The creep damping is proportional to 1/v and the gyroscopic coupling to v:
    // they are kept apart (c_inv_v, c_v) so that the critical-speed search can
    // rebuild C(v) without reassembling (C = c_fixed + c_inv_v / v + c_v v).
    const double gyro_per_v = p.iwy * p.a11 / (a * p.r0);  // gyro / v
    m.c_inv_v(y, y) += 2.0 * p.f11 * (1.0 + roll_state);
    m.BC(y, ua) += 2.0 * p.f11 / v * rho;
    m.K(y, psi) -= 2.0 * p.f11;
    // Spin creep on psi'/v, and the gyroscopic roll moment I_wy (v/r0) psi'
    // mapped onto y by d(phi_w)/dy = a11/a.
    m.c_inv_v(y, psi) += 2.0 * p.f12;
    m.c_v(y, psi) -= gyro_per_v;
    // Gravitational stiffness and contact-angle-difference spin, on y - u_a.
    const double grav = p.n_load * (p.a11 + p.delta) / a - 2.0 * p.f12 * p.delta / (a * p.r0);
    m.K(y, y) += grav;
    m.BK(y, ua) += grav;
    // Crosslevel tilts the wheelset about rail level: its centre of mass is at
    // y - r0 u_c/(2a) (inertia term; the primary springs attach there).
    m.BM(y, uc) += p.r0 * p.mw / (2.0 * a);

    // Yaw: f12 on the lateral creepage, gyroscopic yaw moment -I_wy (v/r0)
    // phi_w' with phi_w' = a11 (y' - u_a')/a + u_c'/(2a).
    m.c_inv_v(psi, y) -= 2.0 * p.f12 * (1.0 + roll_state);
    m.c_v(psi, y) += gyro_per_v;
    m.BC(psi, ua) += -2.0 * p.f12 / v * rho + gyro;
    m.BC(psi, uc) += -v * p.iwy / (2.0 * a * p.r0);
    // Longitudinal creep from the rolling-radius difference lambda (y - u_a).
    const double yaw_y = 2.0 * p.f22 * p.delta / (a * p.r0) - 2.0 * a * p.f33 * p.conicity / p.r0;
    m.K(psi, y) -= yaw_y;
    m.BK(psi, ua) -= yaw_y;
    m.c_inv_v(psi, psi) += 2.0 * p.f22 + 2.0 * a * a * p.f33;
    m.K(psi, psi) += 2.0 * p.f12 - a * p.n_load * p.delta0;
  }
}

void AddBodyInertia(const VehicleParameters& p, LateralMatrices* matrices) {
  LateralMatrices& m = *matrices;
  for (int k = 0; k < 2; ++k) {
    m.M(TruckY(k), TruckY(k)) = p.mt;
    m.M(TruckY(k) + 1, TruckY(k) + 1) = p.itz;
  }
  m.M(kYc, kYc) = p.mc;
  m.M(kPsiC, kPsiC) = p.icz;
  m.M(kPhiC, kPhiC) = p.icx;
}

void AddPrimarySuspension(const VehicleParameters& p, LateralMatrices* matrices) {
  LateralMatrices& m = *matrices;
  const double a = p.a;
  // --- Primary suspension: per wheelset two lateral springs (k_py each) and
  // two longitudinal springs at +-d_p (yaw stiffness 2 k_px d_p^2).
  for (int j = 0; j < 4; ++j) {
    const int k = TruckOf(j), yt = TruckY(k), y = WheelsetY(j);
    const double bj = (j % 2 == 0) ? p.b : -p.b;  // leading wheelset of a truck at +b
    Element e;
    // delta = y_t + b_j psi_t + h_tp phi_t - (y_w - r0 u_c/(2a)), the spring
    // below the truck cg moving +h phi (a point at height z above a cg moves
    // y - z phi).
    e.g(yt) = 1.0;
    e.g(yt + 1) = bj;
    e.g(y) = -1.0;
    e.gu(4 + j) = p.r0 / (2.0 * a);
    e.h = e.g;
    AddTruckRoll(p, k, p.htp, &e);
    AddElement(e, 2.0 * p.kpy, 2.0 * p.cpy, &m);
    Element yaw;
    yaw.g(yt + 1) = 1.0;
    yaw.g(y + 1) = -1.0;
    yaw.h = yaw.g;
    AddElement(yaw, 2.0 * p.kpx * p.dp * p.dp, 2.0 * p.cpx * p.dp * p.dp, &m);
  }
}

// One truck's secondary suspension: two lateral springs, two vertical springs
// at +-d_s (roll), one yaw spring.
void AddSecondarySprings(const VehicleParameters& p, const ModelOptions& o, int k, int yt,
                         double lk, LateralMatrices* matrices) {
  LateralMatrices& m = *matrices;
  // Lateral: delta = (y_c + l_k psi_c + h_cs phi_c) - (y_t - h_ts phi_t).
  Element lat;
  lat.g(kYc) = 1.0;
  lat.g(kPsiC) = lk;
  lat.g(kPhiC) = p.hcs;
  lat.g(yt) = -1.0;
  lat.h = lat.g;
  AddTruckRoll(p, k, p.hts, &lat);
  m.stroke_x[static_cast<size_t>(k)] = lat.g;
  m.stroke_u[static_cast<size_t>(k)] = lat.gu;
  if (!o.printed_truck_hts_sign) {
    AddElement(lat, 2.0 * p.ksy, 2.0 * p.csy, &m);
  } else {
    // Printed variant: the truck row sees y_t + h_ts phi_t instead.
    Element body = lat, truck = lat;
    body.h(yt) = 0.0;
    truck.h.setZero();
    truck.h(yt) = -1.0;
    AddTruckRoll(p, k, -2.0 * p.hts, &truck);
    AddElement(body, 2.0 * p.ksy, 2.0 * p.csy, &m);
    AddElement(truck, 2.0 * p.ksy, 2.0 * p.csy, &m);
  }
  // Vertical pair: roll moment 2 k_z d_s^2 (phi_c - phi_t) on the carbody.
  Element roll;
  roll.g(kPhiC) = 1.0;
  roll.h(kPhiC) = 1.0;
  AddTruckRoll(p, k, -1.0, &roll);
  AddElement(roll, 2.0 * p.kz * p.ds * p.ds, 2.0 * p.csz * p.ds * p.ds, &m);
  Element yaw;
  yaw.g(kPsiC) = 1.0;
  yaw.g(yt + 1) = -1.0;
  yaw.h = yaw.g;
  AddElement(yaw, p.kspsi, p.cspsi, &m);
}

// One truck's active force and torque inputs, its accelerometer and passenger point.
void AddSecondaryOutputs(const VehicleParameters& p, int k, int yt, double lk,
                         LateralMatrices* matrices) {
  LateralMatrices& m = *matrices;
  // Active forces (Appendix B, D): f_k on truck k lateral, reacted by the
  // carbody at the secondary level; tau_k between truck k and carbody yaw.
  m.D(yt, k) = 1.0;
  m.D(kYc, k) = -1.0;
  m.D(kPsiC, k) = -lk;
  m.D(kPhiC, k) = -p.hcs;
  m.D(yt + 1, 2 + k) = 1.0;
  m.D(kPsiC, 2 + k) = -1.0;

  Vec15 acc = Vec15::Zero();
  acc(kYc) = 1.0;
  acc(kPsiC) = lk;
  acc(kPhiC) = p.hcs;
  m.accelerometer[static_cast<size_t>(k)] = acc;
  Vec15 pass = Vec15::Zero();
  pass(kYc) = 1.0;
  pass(kPsiC) = (k == 0) ? p.passenger_x : -p.passenger_x;
  pass(kPhiC) = p.passenger_z;
  m.passenger[static_cast<size_t>(k)] = pass;
}

}  // namespace

LateralMatrices AssembleLateral(const VehicleParameters& p, double v, const ModelOptions& o) {
  std::string why;
  RAILOPT_CHECK(p.IsValid(&why), why);
  RAILOPT_CHECK(v > 0.0 && std::isfinite(v), "speed must be > 0");
  LateralMatrices m;
  m.speed = v;
  m.M.setZero();
  m.C.setZero();
  m.K.setZero();
  m.BK.setZero();
  m.BC.setZero();
  m.BM.setZero();
  m.D.setZero();
  m.c_inv_v.setZero();
  m.c_v.setZero();
  AddWheelsets(p, v, o, &m);
  AddBodyInertia(p, &m);
  AddPrimarySuspension(p, &m);
  for (int k = 0; k < 2; ++k) {
    const int yt = TruckY(k);
    const double lk = (k == 0) ? p.ls : -p.ls;
    AddSecondarySprings(p, o, k, yt, lk, &m);
    AddSecondaryOutputs(p, k, yt, lk, &m);
  }
  // Carbody roll: gravity acting about the secondary level h_cs below the cg.
  m.K(kPhiC, kPhiC) -= p.w * p.hcs;
  m.c_fixed = m.C;
  m.C += m.c_inv_v / v + m.c_v * v;

  m.delay_s = {0.0, 2.0 * p.b / v, 2.0 * p.ls / v, 2.0 * (p.ls + p.b) / v};
  return m;
}

}  // namespace railopt::vehicle
