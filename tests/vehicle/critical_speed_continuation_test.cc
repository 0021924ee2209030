// The critical speed by continuation (critical_speed_continuation.h) against
// the bracket scan and Brent search it replaces, and its pieces.
#include <railopt/vehicle/critical_speed_continuation.h>

#include <random>
#include <string>

#include <gtest/gtest.h>

#include "table_2_4_1.h"

#include "test_constants.h"
#include <railopt/vehicle/pneumatic_car.h>
#include <railopt/vehicle/real_eigenvalues.h>
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {
namespace {

using Cx = std::complex<double>;

Actuator Lag(Actuator::Kind kind, double bandwidth_hz) {
  Actuator a;
  a.kind = kind;
  a.bandwidth_hz = bandwidth_hz;
  return a;
}

StateMatrixOfSpeed OfSpeed(const VehicleParameters& p, double cv, double ca, const Actuator& act) {
  const LateralMatrices m0 = AssembleLateral(p, 100 * kMph);
  return StateMatrixOfSpeed(m0, LocalController(m0, cv, ca), act);
}

// Both searches on one design: the same verdict, and speeds within the
// search tolerance (both are the unstable end of a [stable, unstable]
// bracket of that width around a crossing). Returns the continuation's.
CriticalSpeedResult ExpectSameAsScan(const VehicleParameters& p, const ModelOptions& mo, double cv,
                                     double ca, const Actuator& act, CriticalSpeedOptions o,
                                     const std::string& what) {
  o.method = CriticalSpeedMethod::kScan;
  const CriticalSpeedResult scan = CriticalSpeed(p, mo, cv, ca, act, o);
  o.method = CriticalSpeedMethod::kContinuation;
  const CriticalSpeedResult cont = CriticalSpeed(p, mo, cv, ca, act, o);
  EXPECT_EQ(cont.found, scan.found) << what;
  EXPECT_EQ(cont.unstable_at_min, scan.unstable_at_min) << what;
  if (scan.found) {
    EXPECT_NEAR(cont.speed_mph, scan.speed_mph, o.tolerance_mph) << what;
  }
  EXPECT_FALSE(scan.by_continuation) << what;
  EXPECT_EQ(cont.by_continuation, cont.fallback_reason.empty()) << what;
  return cont;
}

TEST(ShiftedStateSolverTest, SolvesTheShiftedSystemAndItsAdjoint) {
  // The eliminated x' = v rows make no approximation: the backward errors are
  // those of an LU (~1e-16 |A - sigma I| |z|; 1e-13 leaves room for growth).
  for (const Actuator& act :
       {Actuator{}, Lag(Actuator::Kind::kLag1, 3.0), Lag(Actuator::Kind::kLag2, 5.0)}) {
    const Eigen::MatrixXd a = OfSpeed(VehicleParameters{}, 750.0, 33.3, act).At(190 * kMph);
    for (const Cx sigma : {Cx(0.0, 27.0), Cx(-2.0, 5.0), Cx(0.3, 0.0)}) {
      ShiftedStateSolver solver;
      ASSERT_TRUE(solver.Factor(a, sigma));
      Eigen::MatrixXcd shifted = a.cast<Cx>();
      shifted.diagonal().array() -= sigma;
      const Eigen::VectorXcd b = Eigen::VectorXcd::LinSpaced(a.rows(), Cx(1.0, 2.0), Cx(-3.0, 1.0));
      const Eigen::VectorXcd z = solver.Solve(b), w = solver.SolveAdjoint(b);
      const double scale = shifted.norm();
      EXPECT_LT((shifted * z - b).norm() / (scale * z.norm()), 1e-13);
      EXPECT_LT((shifted.adjoint() * w - b).norm() / (scale * w.norm()), 1e-13);
    }
  }
  // A matrix without the layout is refused.
  ShiftedStateSolver solver;
  EXPECT_FALSE(solver.Factor(Eigen::MatrixXd::Identity(32, 32), Cx(1.0, 1.0)));
}

// The rightmost eigenvalue of A(v) (Im >= 0) by a full solve.
Cx Rightmost(const StateMatrixOfSpeed& of_speed, double v, Eigen::VectorXcd* all) {
  Eigen::MatrixXd a = of_speed.At(v);
  EXPECT_TRUE(RealEigenvalues(&a, all));
  Eigen::Index k = 0;
  all->real().maxCoeff(&k);
  return (*all)(k).imag() < 0 ? std::conj((*all)(k)) : (*all)(k);
}

TEST(EigenvalueTrackerTest, FollowsAnEigenvalueAndItsDerivative) {
  const StateMatrixOfSpeed of_speed =
      OfSpeed(VehicleParameters{}, 750.0, 33.3, Lag(Actuator::Kind::kLag1, 3.0));
  EigenvalueTracker tracker(of_speed);
  Eigen::VectorXcd ev;
  // The hunting mode, the rightmost eigenvalue at 250 mph, followed to 200 mph:
  // an eigenvalue of A(200 mph) there, to the accuracy the walk asks away
  // from a crossing (1e-4 of the real part's distance to zero): observed
  // 1.2e-4 against the 4.3e-5 asked, the iteration's error estimate being low
  // with the other truck's mode 0.04 1/s away; 1e-3 of the real part bounds it.
  const Cx hunting = Rightmost(of_speed, 250 * kMph, &ev);
  TrackedEigenvalue at_250, at_200;
  ASSERT_TRUE(tracker.Seed(250 * kMph, hunting, &at_250));
  EXPECT_LT(std::abs(at_250.lambda - hunting), 1e-8 * std::abs(hunting));
  ASSERT_TRUE(tracker.Follow(at_250, 200 * kMph, nullptr, &at_200));
  Rightmost(of_speed, 200 * kMph, &ev);
  EXPECT_LT((ev.array() - at_200.lambda).abs().minCoeff(), 1e-3 * std::abs(at_200.lambda.real()));
  // d(lambda)/dv from the eigenvectors against a central difference of seeded
  // eigenvalues (step 0.1 mph: truncation and the seeds' 1e-8 relative
  // accuracy are ~1e-6 of the derivative).
  const double v = 200 * kMph, h = 0.1 * kMph;
  TrackedEigenvalue at, up, down;
  ASSERT_TRUE(tracker.Seed(v, Rightmost(of_speed, v, &ev), &at));
  ASSERT_TRUE(tracker.Seed(v + h, Rightmost(of_speed, v + h, &ev), &up));
  ASSERT_TRUE(tracker.Seed(v - h, Rightmost(of_speed, v - h, &ev), &down));
  const Cx difference = (up.lambda - down.lambda) / (2.0 * h);
  EXPECT_LT(std::abs(at.dlambda_dv - difference), 1e-4 * std::abs(difference));
  EXPECT_GT(tracker.factorizations(), 0);
}

TEST(CriticalSpeedContinuationTest, TheThesisDesignsAsTheScan) {
  const Actuator ideal, lag1 = Lag(Actuator::Kind::kLag1, 3.0);
  const Actuator lag2 = Lag(Actuator::Kind::kLag2, 5.0), lag1_5 = Lag(Actuator::Kind::kLag1, 5.0);
  VehicleParameters printed_f33 = Table241();
  printed_f33.f33 = 8.0e6;  // the window 53.7-74 mph (the second kinematic mode at 10 mph)
  ModelOptions no_roll_creep;
  no_roll_creep.roll_rate_creep_on_states = false;
  struct Case {
    const char* what;
    VehicleParameters p;
    ModelOptions mo;
    double cv, ca;
    Actuator act;
  };
  const Case cases[] = {
      {"passive Table 3.4.1", {}, {}, 0, 0, ideal},
      {"passive Table 2.4.1", Table241(), {}, 0, 0, ideal},
      {"printed f33 window", printed_f33, {}, 0, 0, ideal},
      {"no roll-rate creep", {}, no_roll_creep, 0, 0, ideal},
      {"local ideal", {}, {}, 750.0, 33.3, ideal},
      {"local lag1 3 Hz", {}, {}, 750.0, 33.3, lag1},
      {"local lag2 5 Hz", {}, {}, 750.0, 33.3, lag2},
      {"Table 3.4.3 gains lag1 5 Hz", {}, {}, 1000.0, 83.3, lag1_5},
  };
  for (const Case& c : cases) {
    const CriticalSpeedResult r = ExpectSameAsScan(c.p, c.mo, c.cv, c.ca, c.act, {}, c.what);
    EXPECT_TRUE(r.by_continuation) << c.what << ": " << r.fallback_reason;
    // Three full eigenvalue solves (v_min, v_max, the check) instead of 13-21.
    EXPECT_EQ(r.evaluations, 3) << c.what;
  }
}

TEST(CriticalSpeedContinuationTest, RandomGainsOfTheStudyBoxesAsTheScan) {
  // studies/pareto-ride-power-stroke.toml's box: cv 0-30000 lb-s/ft, ca 0-3000
  // lb-s^2/ft, lag1 bandwidth 0.5-20 Hz; an ideal and a lag2 actuator too.
  std::mt19937 rng(34);
  std::uniform_real_distribution<double> cv(0.0, 30000.0 / 12.0), ca(0.0, 3000.0 / 12.0);
  std::uniform_real_distribution<double> bandwidth(0.5, 20.0);
  int continued = 0, cases = 0;
  for (int i = 0; i < 60; ++i, ++cases) {
    const Actuator::Kind kinds[] = {Actuator::Kind::kIdeal, Actuator::Kind::kLag1,
                                    Actuator::Kind::kLag2};
    const Actuator act = Lag(kinds[i % 3], bandwidth(rng));
    const double g_v = cv(rng), g_a = ca(rng);
    const CriticalSpeedResult r = ExpectSameAsScan(
        {}, {}, g_v, g_a, act, {},
        "design " + std::to_string(i) + " cv " + std::to_string(g_v) + " ca " +
            std::to_string(g_a) + " bandwidth " + std::to_string(act.bandwidth_hz));
    continued += r.by_continuation ? 1 : 0;
  }
  // The fallback is the exception: most designs are answered by continuation.
  EXPECT_GE(continued, cases * 9 / 10);
}

TEST(CriticalSpeedContinuationTest, ThePneumaticCarAsTheScan) {
  VehicleModel model;
  ParameterSet ps(&model.schema());
  ps.Set("control.law", std::string("local"), kHere);
  ps.Set("actuator.dynamics", std::string("pneumatic"), kHere);
  ps.Set("valve.bandwidth_hz", 20.0, kHere);
  const VehicleDesign d = DesignFromParameters(ps);
  ASSERT_TRUE(d.pneumatic.has_value());
  for (const double valve_gain : {1.0, 0.5, 0.2}) {
    const Actuator act = VehicleActuatorOf(*d.pneumatic, valve_gain);
    ASSERT_TRUE(act.stroke_coupled());
    const CriticalSpeedResult r = ExpectSameAsScan(d.vehicle, d.model, d.cv, d.ca, act, d.critical,
                                                   "pneumatic N " + std::to_string(valve_gain));
    EXPECT_TRUE(r.by_continuation) << r.fallback_reason;
  }
}

TEST(CriticalSpeedContinuationTest, TheRangesEnds) {
  const VehicleParameters p;
  CriticalSpeedOptions o;
  o.v_max_mph = 150.0;  // stable throughout: below the 194.5 mph crossing
  EXPECT_FALSE(ExpectSameAsScan(p, {}, 0, 0, {}, o, "no crossing").found);
  o.v_min_mph = 250.0;  // unstable at the start
  o.v_max_mph = 400.0;
  const CriticalSpeedResult at_min = ExpectSameAsScan(p, {}, 0, 0, {}, o, "unstable at v_min");
  EXPECT_TRUE(at_min.unstable_at_min);
  EXPECT_EQ(at_min.speed_mph, 250.0);
  // The crossing (194.45 mph) just inside either end of the range.
  o.v_min_mph = 194.43;
  o.v_max_mph = 400.0;
  ExpectSameAsScan(p, {}, 0, 0, {}, o, "crossing at v_min");
  o.v_min_mph = 10.0;
  o.v_max_mph = 194.47;
  ExpectSameAsScan(p, {}, 0, 0, {}, o, "crossing at v_max");
}

}  // namespace
}  // namespace railopt::vehicle
