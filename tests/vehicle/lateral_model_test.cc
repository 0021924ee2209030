#include <railopt/vehicle/lateral_model.h>

#include <cmath>

#include <gtest/gtest.h>

#include "test_constants.h"
#include <railopt/vehicle/eigen_analysis.h>

namespace railopt::vehicle {
namespace {

// Relative agreement at round-off level (the assembly adds a handful of terms).
void ExpectRel(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual, expected, 1e-10 * std::max(1.0, std::abs(expected))) << what;
}

TEST(LateralModelTest, SuspensionMatricesAreSymmetricWithoutContactTerms) {
  // Remove the wheel-rail (creep, gravitational, gyroscopic), roll-coupling
  // (a11) and gravity terms: what is left is the springs and dampers, whose
  // stiffness and damping matrices must be symmetric. A sign slip in any
  // element coupling breaks this.
  VehicleParameters p;
  p.a11 = 0.0;
  p.f11 = p.f33 = 1e-12;
  p.f12 = p.f22 = 0.0;
  p.n_load = 0.0;
  p.delta0 = 0.0;
  p.iwy = 0.0;
  p.w = 0.0;
  const LateralMatrices m = AssembleLateral(p, 100 * kMph);
  EXPECT_LT((m.K - m.K.transpose()).norm(), 1e-12 * m.K.norm());
  EXPECT_LT((m.C - m.C.transpose()).norm(), 1e-12 * m.C.norm());
  // Positive semi-definite springs: eigenvalues >= 0 (round-off allowance).
  Eigen::SelfAdjointEigenSolver<Mat15> es(0.5 * (m.K + m.K.transpose()));
  EXPECT_GT(es.eigenvalues().minCoeff(), -1e-9 * m.K.norm());
  // Mass matrix diagonal and positive.
  EXPECT_TRUE(m.M.isDiagonal());
  EXPECT_GT(m.M.diagonal().minCoeff(), 0.0);
}

TEST(LateralModelTest, OnlyContactGyroAndGravityTermsAreNonSymmetric) {
  // With every term on: the antisymmetric part of K and C must lie entirely in
  // the wheelset rows/columns and in the a11 roll-coupling columns.
  VehicleParameters p;
  const LateralMatrices m = AssembleLateral(p, 100 * kMph);
  VehicleParameters q = p;
  q.a11 = 0.0;
  q.w = 0.0;
  const LateralMatrices n = AssembleLateral(q, 100 * kMph);
  // The gyroscopic (-+ I_wy v a11/(a r0)) and f12 creep couplings of C are
  // skew, so C(y, psi) + C(psi, y) is only the roll-rate part of f12.
  ExpectRel(m.C(kYw1, kPsiW1) + m.C(kPsiW1, kYw1), -2 * p.f12 / (100 * kMph) * p.r0 * p.a11 / p.a,
            "gyro and creep skew");
  // Truck/carbody block without a11 and gravity is symmetric.
  for (int r : {kYt1, kPsiT1, kYt2, kPsiT2, kYc, kPsiC, kPhiC})
    for (int c : {kYt1, kPsiT1, kYt2, kPsiT2, kYc, kPsiC, kPhiC})
      ExpectRel(n.K(r, c), n.K(c, r), "truck/carbody stiffness symmetric");
}

TEST(LateralModelTest, TermByTermAgainstAppendixA) {
  // The printed Appendix A terms that are not affected by an OCR error
  // (docs/vehicle.md lists the ones that are). K, C are on the left-hand side,
  // so a printed right-hand-side coefficient appears with the opposite sign.
  const VehicleParameters p;
  const double v = 100 * kMph, a = p.a, r = p.a11 / a;
  const LateralMatrices m = AssembleLateral(p, v);
  ExpectRel(m.K(kYw1, kYw1), 2 * (p.kpy + p.n_load / (2 * a) * p.a11 - p.kpy * p.htp * r / 2),
            "w1 lateral stiffness");
  ExpectRel(m.K(kYw1, kYw2), -p.kpy * p.htp * r, "w1-w2 via truck roll");
  ExpectRel(m.K(kYw1, kPsiW1), -2 * p.f11, "2 f11 psi");
  ExpectRel(m.K(kYw1, kYt1), -2 * p.kpy, "2 kpy y_t1");
  ExpectRel(m.K(kYw1, kPsiT1), -2 * p.kpy * p.b, "2 kpy b psi_t1");
  ExpectRel(m.K(kYw2, kPsiT1), 2 * p.kpy * p.b, "trailing wheelset -2 kpy b psi_t1");
  ExpectRel(m.C(kYw1, kYw1), 2 * p.f11 / v * (1 + p.r0 * r) + 2 * p.cpy - p.cpy * p.htp * r,
            "w1 lateral damping incl. roll-rate creep");
  ExpectRel(m.C(kYw1, kPsiW1), 2 * p.f12 / v - v * p.iwy * r / p.r0, "f12 and gyroscopic");
  ExpectRel(m.K(kPsiW1, kYw1), 2 * a * p.f33 * p.conicity / p.r0, "rolling radius difference");
  ExpectRel(m.C(kPsiW1, kPsiW1), 2 * p.f22 / v + 2 * a * a * p.f33 / v + 2 * p.cpx * p.dp * p.dp,
            "yaw damping (printed bracket misplaced)");
  ExpectRel(m.K(kPsiW1, kPsiW1), 2 * p.kpx * p.dp * p.dp - a * p.n_load * p.delta0 + 2 * p.f12,
            "yaw stiffness");
  ExpectRel(m.K(kPsiT1, kPsiT1), 4 * p.kpy * p.b * p.b + p.kspsi + 4 * p.kpx * p.dp * p.dp,
            "truck yaw stiffness");
  ExpectRel(m.K(kYt1, kYt1), 4 * p.kpy + 2 * p.ksy, "truck lateral stiffness");
  ExpectRel(m.K(kYt1, kPsiC), -2 * p.ksy * p.ls, "2 ksy l psi_c");
  ExpectRel(m.K(kYt2, kPsiC), 2 * p.ksy * p.ls, "trailing truck -2 ksy l psi_c");
  ExpectRel(m.K(kYt1, kPhiC), -2 * p.ksy * p.hcs, "2 ksy hcs phi_c");
  // Truck lateral, corrected h_ts sign (action-reaction with the carbody rows).
  ExpectRel(m.K(kYt1, kYw1), -(2 * p.kpy - r * (2 * p.kpy * p.htp - p.ksy * p.hts)),
            "truck lateral on y_w1 (h_ts sign corrected)");
  ExpectRel(m.K(kYc, kYw1), r * p.hts * p.ksy, "carbody lateral on y_w1");
  ExpectRel(m.K(kPsiC, kYw1), r * p.hts * p.ls * p.ksy, "carbody yaw on y_w1");
  ExpectRel(m.K(kPsiC, kYw3), -r * p.hts * p.ls * p.ksy, "carbody yaw on y_w3");
  ExpectRel(m.K(kPsiC, kPsiC), 4 * p.ls * p.ls * p.ksy + 2 * p.kspsi, "carbody yaw stiffness");
  ExpectRel(m.K(kYc, kYc), 4 * p.ksy, "carbody lateral stiffness");
  ExpectRel(m.K(kYc, kPhiC), 4 * p.hcs * p.ksy, "4 hcs ksy phi_c");
  ExpectRel(m.K(kPhiC, kYw1), -r * (p.ds * p.ds * p.kz - p.hcs * p.hts * p.ksy), "roll on y_w1");
  ExpectRel(m.K(kPhiC, kPhiC), 4 * p.hcs * p.hcs * p.ksy + 4 * p.ds * p.ds * p.kz - p.hcs * p.w,
            "roll stiffness");
  ExpectRel(m.C(kPhiC, kPhiC), 4 * p.hcs * p.hcs * p.csy + 4 * p.ds * p.ds * p.csz, "roll damping");
  // Alignment inputs (u1, u2, u5, u13).
  ExpectRel(m.BK(kYw1, 0), 2 * (p.n_load / (2 * a) * p.a11 - p.kpy * p.htp * r / 2), "u1 u_a");
  ExpectRel(m.BK(kYw1, 1), -p.kpy * p.htp * r, "u1 u_a(t-2b/v)");
  ExpectRel(m.BC(kYw1, 0), 2 * p.r0 * p.f11 * r / v - p.cpy * p.htp * r, "u1 u_a'");
  ExpectRel(m.BC(kPsiW1, 0), -(2 * p.f12 * r * p.r0 / v - p.iwy * v * r / p.r0), "u2 u_a'");
  ExpectRel(m.BK(kPsiW1, 0), 2 * a * p.f33 * p.conicity / p.r0, "u2 u_a");
  ExpectRel(m.BK(kYt1, 0), r * (2 * p.kpy * p.htp - p.ksy * p.hts), "u5 u_a (h_ts corrected)");
  ExpectRel(m.BK(kYc, 0), r * p.hts * p.ksy, "u13");
  // Crosslevel inputs (u1, u2, u5, u6, u15).
  ExpectRel(m.BM(kYw1, 4), p.r0 * p.mw / (2 * a), "u1 u_c''");
  ExpectRel(m.BK(kYw1, 4), p.r0 * p.kpy / a + p.kpy * p.htp / (2 * a), "u1 u_c");
  ExpectRel(m.BK(kYw1, 5), p.kpy * p.htp / (2 * a), "u1 u_c(t-2b/v)");
  ExpectRel(m.BC(kPsiW1, 4), -p.iwy * v / (2 * a * p.r0), "u2 u_c'");
  ExpectRel(m.BK(kYt1, 4), -p.r0 * p.kpy / a - (4 * p.kpy * p.htp - 2 * p.ksy * p.hts) / (4 * a),
            "u5 u_c");
  ExpectRel(m.BK(kPsiT1, 4), -p.b * p.r0 * p.kpy / a, "u6 u_c (garbled 'h' is b/a)");
  ExpectRel(m.BK(kPsiT1, 5), p.b * p.r0 * p.kpy / a, "u6 u_c(t-2b/v)");
  ExpectRel(m.BK(kPhiC, 4), (p.ds * p.ds * p.kz - p.ksy * p.hcs * p.hts) / (2 * a), "u15 u_c");
  ExpectRel(m.BC(kPhiC, 4), (p.ds * p.ds * p.csz - p.csy * p.hcs * p.hts) / (2 * a),
            "u15 u_c' (printed sign is wrong)");
  // Delays.
  EXPECT_DOUBLE_EQ(m.delay_s[1], 2 * p.b / v);
  EXPECT_DOUBLE_EQ(m.delay_s[2], 2 * p.ls / v);
  EXPECT_DOUBLE_EQ(m.delay_s[3], 2 * (p.ls + p.b) / v);
}

TEST(LateralModelTest, SecondaryLateralForcesBalanceBetweenTruckAndCarbody) {
  // Action and reaction: the secondary lateral spring's lateral forces on the
  // truck and on the carbody sum to zero for every state, including the truck
  // roll a11 y_w / (2a). The printed h_ts sign of the truck rows breaks it.
  VehicleParameters p;
  VehicleParameters q = p;
  q.ksy = 0.0;
  for (bool printed : {false, true}) {
    ModelOptions o;
    o.printed_truck_hts_sign = printed;
    const Mat15 dk = AssembleLateral(p, 100 * kMph, o).K - AssembleLateral(q, 100 * kMph, o).K;
    const double balance = std::abs(dk(kYt1, kYw1) + dk(kYc, kYw1));
    if (printed)
      EXPECT_GT(balance, 1e-3 * std::abs(dk(kYc, kYw1)));
    else
      EXPECT_LT(balance, 1e-10 * std::abs(dk(kYc, kYw1)));
    // The carbody/truck-only columns balance in both variants.
    EXPECT_NEAR(dk(kYt1, kYc) + dk(kYc, kYc) / 2, 0.0, 1e-9 * dk(kYc, kYc));
  }
}

TEST(LateralModelTest, PassiveCarIsStableBelowAndUnstableAboveCriticalSpeed) {
  const VehicleParameters p;
  const CriticalSpeedResult r = CriticalSpeed(p, {}, 0, 0, Actuator{}, {});
  ASSERT_TRUE(r.found);
  for (double v : {20.0, 60.0, 100.0, 150.0, 0.98 * r.speed_mph})
    EXPECT_LT(SpectralAbscissa(StateMatrix(AssembleLateral(p, v * kMph), {}, {})), 0.0) << v;
  EXPECT_GT(SpectralAbscissa(StateMatrix(AssembleLateral(p, 1.02 * r.speed_mph * kMph), {}, {})),
            0.0);
}

}  // namespace
}  // namespace railopt::vehicle
