// The critical-speed search (bracket + Brent) and the speed-split state matrix.
#include <railopt/vehicle/eigen_analysis.h>

#include <gtest/gtest.h>

#include "table_2_4_1.h"

#include "test_constants.h"
#include <railopt/vehicle/real_eigenvalues.h>

namespace railopt::vehicle {
namespace {

TEST(EigenAnalysisTest, StateMatrixOfSpeedEqualsTheAssembledOne) {
  Actuator act;
  act.kind = Actuator::Kind::kLag2;
  act.bandwidth_hz = 4.0;
  const VehicleParameters p;
  const LateralMatrices m0 = AssembleLateral(p, 100 * kMph);
  const ControlGains g = LocalController(m0, 750.0, 33.3);
  const StateMatrixOfSpeed of_speed(m0, g, act);
  for (double mph : {10.0, 77.0, 194.0, 500.0}) {
    const Eigen::MatrixXd direct = StateMatrix(AssembleLateral(p, mph * kMph), g, act);
    EXPECT_LT((of_speed.At(mph * kMph) - direct).norm(), 1e-12 * direct.norm()) << mph;
  }
}

// Stable just below the reported speed, unstable at it: the search's answer
// brackets the crossing to its tolerance, checked by independent eigenvalue
// solves (Eigen::EigenSolver, not the fast solver the search uses). The matrix
// is balanced first: unbalanced, EigenSolver's abscissa of the lag2 loop near
// its crossing is off by ~4e-5 1/s (long double and balanced solves agree to
// 4e-8), enough to move the crossing by ~0.01 mph.
void ExpectCrossingAt(const VehicleParameters& p, double cv, double ca, const Actuator& act,
                      const char* what) {
  CriticalSpeedOptions o;
  const CriticalSpeedResult r = CriticalSpeed(p, {}, cv, ca, act, o);
  ASSERT_TRUE(r.found) << what;
  const LateralMatrices m0 = AssembleLateral(p, 100 * kMph);
  const ControlGains g = LocalController(m0, cv, ca);
  auto abscissa = [&](double mph) {
    Eigen::MatrixXd a = StateMatrix(AssembleLateral(p, mph * kMph), g, act);
    BalanceInPlace(&a);
    const Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
    return es.eigenvalues().real().maxCoeff();
  };
  EXPECT_GT(abscissa(r.speed_mph), 0.0) << what << " " << r.speed_mph;
  EXPECT_LT(abscissa(r.speed_mph - 0.1), 0.0) << what << " " << r.speed_mph;
  // Brent instead of the previous Illinois regula falsi: 23-27 solves before.
  EXPECT_LE(r.evaluations, 20) << what;
}

TEST(EigenAnalysisTest, CriticalSpeedBracketsTheCrossing) {
  Actuator lag1, lag2;
  lag1.kind = Actuator::Kind::kLag1;
  lag1.bandwidth_hz = 3.0;
  lag2.kind = Actuator::Kind::kLag2;
  lag2.bandwidth_hz = 5.0;
  ExpectCrossingAt(VehicleParameters{}, 0, 0, Actuator{}, "passive");
  ExpectCrossingAt(VehicleParameters{}, 750.0, 33.3, Actuator{}, "ideal");
  ExpectCrossingAt(VehicleParameters{}, 750.0, 33.3, lag1, "lag1");
  ExpectCrossingAt(VehicleParameters{}, 750.0, 33.3, lag2, "lag2");
}

TEST(EigenAnalysisTest, LowestInstabilityWindowIsFound) {
  // Table 2.4.1 with the printed f33 = 8.0e6 lb: unstable from ~53.7 mph in a
  // window that closes again below ~74 mph; the search must return the start
  // of that window, not the high-speed critical speed.
  VehicleParameters q = Table241();
  q.f33 = 8.0e6;
  const CriticalSpeedResult r = CriticalSpeed(q, {}, 0, 0, Actuator{}, {});
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.speed_mph, 53.7, 0.5);
}

TEST(EigenAnalysisTest, StableThroughoutAndUnstableAtTheStart) {
  CriticalSpeedOptions o;
  o.v_max_mph = 150.0;  // below the 194 mph critical speed
  const CriticalSpeedResult none = CriticalSpeed(VehicleParameters{}, {}, 0, 0, {}, o);
  EXPECT_FALSE(none.found);
  o.v_min_mph = 250.0;
  o.v_max_mph = 400.0;
  const CriticalSpeedResult at_min = CriticalSpeed(VehicleParameters{}, {}, 0, 0, {}, o);
  EXPECT_TRUE(at_min.found);
  EXPECT_TRUE(at_min.unstable_at_min);
  EXPECT_EQ(at_min.speed_mph, 250.0);
}

}  // namespace
}  // namespace railopt::vehicle
