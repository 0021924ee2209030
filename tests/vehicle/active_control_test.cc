#include <railopt/vehicle/active_control.h>

#include <cmath>
#include <complex>

#include <gtest/gtest.h>

#include "test_constants.h"
#include <railopt/vehicle/eigen_analysis.h>

namespace railopt::vehicle {
namespace {

constexpr double kTwoPi = 6.283185307179586;

TEST(ActuatorTest, LagResponsesAtTheirBandwidth) {
  Actuator a;
  a.kind = Actuator::Kind::kLag1;
  a.bandwidth_hz = 3.0;
  const std::complex<double> h = a.Response(kTwoPi * 3.0);
  EXPECT_NEAR(std::abs(h), 1.0 / std::sqrt(2.0), 1e-12);  // -3 dB at the break (3.3)
  EXPECT_NEAR(std::arg(h), -kTwoPi / 8, 1e-12);           // -45 deg
  a.kind = Actuator::Kind::kLag2;
  a.damping_ratio = 0.707;
  const std::complex<double> h2 = a.Response(kTwoPi * 3.0);
  EXPECT_NEAR(std::abs(h2), 1.0 / (2 * 0.707), 1e-12);  // 1/(2 xi) at omega_n
  EXPECT_NEAR(std::arg(h2), -kTwoPi / 4, 1e-12);        // -90 deg
  a.kind = Actuator::Kind::kIdeal;
  EXPECT_EQ(a.Response(100.0), std::complex<double>(1.0, 0.0));
}

TEST(ActuatorTest, StateSpaceMatchesTransferFunction) {
  for (auto kind : {Actuator::Kind::kLag1, Actuator::Kind::kLag2}) {
    Actuator act;
    act.kind = kind;
    act.bandwidth_hz = 4.0;
    act.damping_ratio = 0.5;
    Eigen::MatrixXd a;
    Eigen::VectorXd b;
    Eigen::RowVectorXd c;
    double d;
    act.StateSpace(&a, &b, &c, &d);
    for (double w : {0.3, 5.0, 25.0, 200.0}) {
      const Eigen::MatrixXcd s =
          std::complex<double>(0, w) * Eigen::MatrixXcd::Identity(a.rows(), a.rows()) -
          a.cast<std::complex<double>>();
      const std::complex<double> h =
          (c.cast<std::complex<double>>() * s.inverse() * b.cast<std::complex<double>>())(0) + d;
      EXPECT_NEAR(std::abs(h - act.Response(w)), 0.0, 1e-12) << w;
      EXPECT_NEAR(std::abs(act.Laplace({0, w}) - act.Response(w)), 0.0, 1e-12);
    }
  }
}

TEST(ActuatorTest, ConjugatedLagIsTheComplexConjugateOfTheCausalLag) {
  // model.conjugated_lag: the sign slip j w -> -j w, a phase lead of the lag's
  // magnitude, with no state-space form (not causal).
  for (auto kind : {Actuator::Kind::kLag1, Actuator::Kind::kLag2}) {
    Actuator causal;
    causal.kind = kind;
    causal.bandwidth_hz = 3.0;
    Actuator lead = causal;
    lead.conjugated = true;
    for (double w : {0.5, kTwoPi * 3.0, 80.0}) {
      EXPECT_EQ(lead.Response(w), std::conj(causal.Response(w))) << w;
      EXPECT_EQ(lead.CausalResponse(w), causal.Response(w)) << w;
    }
    // At the 3 Hz break: +45 deg (lag1), +90 deg (lag2).
    EXPECT_NEAR(std::arg(lead.Response(kTwoPi * 3.0)),
                kind == Actuator::Kind::kLag1 ? kTwoPi / 8 : kTwoPi / 4, 1e-12);
    EXPECT_TRUE(causal.rational());
    EXPECT_FALSE(lead.rational());
    std::string why;
    EXPECT_TRUE(lead.IsValid(&why)) << why;
  }
  Actuator pneumatic;
  pneumatic.kind = Actuator::Kind::kPneumatic;
  pneumatic.conjugated = true;
  std::string why;
  EXPECT_FALSE(pneumatic.IsValid(&why));
}

TEST(ActuatorTest, MeasuredResponseInterpolatesAndValidates) {
  Actuator a;
  a.kind = Actuator::Kind::kMeasured;
  a.table_hz = {1.0, 10.0};
  a.table_magnitude = {1.0, 0.5};
  a.table_phase_rad = {0.0, -1.0};
  std::string why;
  ASSERT_TRUE(a.IsValid(&why)) << why;
  const std::complex<double> h = a.Response(kTwoPi * std::sqrt(10.0));  // log midpoint
  EXPECT_NEAR(std::abs(h), 0.75, 1e-12);
  EXPECT_NEAR(std::arg(h), -0.5, 1e-12);
  a.table_hz = {1.0, 1.0};
  EXPECT_FALSE(a.IsValid(&why));
}

TEST(ActiveControlTest, PrintedGainSignsDestabilizeTheLoop) {
  // Appendix B prints Km, Kc rows -C_a, -C_v with D's carbody rows -1: with the
  // thesis' positive gains that is negative sky-hook damping. Our sign (F =
  // Cv v + Ca a on the truck, -F on the carbody) is stable.
  const VehicleParameters p;
  const LateralMatrices m = AssembleLateral(p, 100 * kMph);
  const ControlGains good = LocalController(m, 9000.0 / 12, 400.0 / 12);
  ControlGains printed = good;
  printed.km = -good.km;
  printed.kc = -good.kc;
  EXPECT_LT(SpectralAbscissa(StateMatrix(m, good, Actuator{})), 0.0);
  EXPECT_GT(SpectralAbscissa(StateMatrix(m, printed, Actuator{})), 0.0);
}

TEST(ActiveControlTest, ClosedLoopPolesAreZerosOfTheFrequencyDomainMatrix) {
  // Links the two solution paths: every eigenvalue s of the state matrix
  // (with actuator states; the lag on the whole command) makes the eq 3.4.5
  // matrix Z(s) = K - TF D Kk + s (C - TF D Kc) + s^2 (M - TF D Km) singular.
  const VehicleParameters p;
  const LateralMatrices m = AssembleLateral(p, 100 * kMph);
  const ControlGains g = LocalController(m, 9000.0 / 12, 400.0 / 12);
  for (auto kind : {Actuator::Kind::kIdeal, Actuator::Kind::kLag1, Actuator::Kind::kLag2}) {
    Actuator act;
    act.kind = kind;
    act.bandwidth_hz = 3.0;
    const Eigen::MatrixXd a = StateMatrix(m, g, act);
    Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
    int checked = 0;
    for (int i = 0; i < a.rows(); ++i) {
      const std::complex<double> s = es.eigenvalues()(i);
      // Far poles: Z(s) conditioning is poor there. 1e-7 below: Z spans ~8 decades
      // of scale (creep vs carbody terms), a regular Z has ratio >> 1e-6.
      if (std::abs(s) > 2000.0) continue;
      const std::complex<double> tf = act.Laplace(s);
      using CM = Eigen::Matrix<std::complex<double>, kDof, kDof>;
      const CM z =
          m.K.cast<std::complex<double>>() - tf * (m.D * g.kk).cast<std::complex<double>>() +
          s * (m.C.cast<std::complex<double>>() - tf * (m.D * g.kc).cast<std::complex<double>>()) +
          s * s *
              (m.M.cast<std::complex<double>>() - tf * (m.D * g.km).cast<std::complex<double>>());
      // Dynamic size: GCC 12 reads the fixed-size SVD's storage as maybe-uninitialized.
      Eigen::JacobiSVD<Eigen::MatrixXcd> svd(z);
      const double ratio = svd.singularValues()(kDof - 1) / svd.singularValues()(0);
      EXPECT_LT(ratio, 1e-7) << "kind " << static_cast<int>(kind) << " s = " << s;
      ++checked;
    }
    EXPECT_GE(checked, 20);
  }
}

}  // namespace
}  // namespace railopt::vehicle
