#include <railopt/vehicle/real_eigenvalues.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <railopt/vehicle/eigen_analysis.h>

namespace railopt::vehicle {
namespace {

// Largest distance from an eigenvalue of `a` to the nearest unused one of `b`.
double MatchError(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  std::vector<bool> used(static_cast<size_t>(b.size()), false);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    double best = 1e300;
    Eigen::Index k = -1;
    for (Eigen::Index j = 0; j < b.size(); ++j)
      if (!used[static_cast<size_t>(j)] && std::abs(a(i) - b(j)) < best) {
        best = std::abs(a(i) - b(j));
        k = j;
      }
    used[static_cast<size_t>(k)] = true;
    worst = std::max(worst, best);
  }
  return worst;
}

// An n x n matrix of independent normal entries times `scale`.
Eigen::MatrixXd RandomMatrix(int n, double scale, std::mt19937* rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = scale * normal(*rng);
  return a;
}

TEST(RealEigenvaluesTest, MatchesEigenSolverOnRandomMatrices) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 120; ++trial) {
    const int n = 1 + trial % 40;
    const Eigen::MatrixXd a = RandomMatrix(n, std::pow(10.0, trial % 5 - 2), &rng);
    Eigen::MatrixXd work = a;
    Eigen::VectorXcd lambda;
    ASSERT_TRUE(RealEigenvalues(&work, &lambda)) << trial;
    const Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
    EXPECT_LT(MatchError(lambda, es.eigenvalues()), 1e-11 * a.norm()) << trial;
  }
}

TEST(RealEigenvaluesTest, KnownSpectra) {
  // Companion-like 2x2 blocks: eigenvalues -1 +- 2j and 3; a triangular matrix.
  Eigen::MatrixXd a(3, 3);
  a << -1, 2, 0, -2, -1, 0, 0, 0, 3;
  Eigen::VectorXcd l;
  Eigen::MatrixXd w = a;
  ASSERT_TRUE(RealEigenvalues(&w, &l));
  Eigen::VectorXcd expect(3);
  expect << std::complex<double>(-1, 2), std::complex<double>(-1, -2), 3.0;
  EXPECT_LT(MatchError(l, expect), 1e-13);
  EXPECT_NEAR(FastSpectralAbscissa(a), 3.0, 1e-13);
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(4, 4);
  t.diagonal() << 4, -3, 2, -1;
  t(0, 3) = 5;
  t(1, 2) = -7;
  EXPECT_NEAR(FastSpectralAbscissa(t), 4.0, 1e-13);
}

// The Table 3.4.1 car's state matrix at `mph`, passive or with the local
// controller (Cv 750 lb-s/in, Ca 33.3 lb-s^2/in) and 3 Hz first-order actuators.
Eigen::MatrixXd TableCarStateMatrix(double mph, bool active) {
  const LateralMatrices m = AssembleLateral(VehicleParameters{}, mph * 17.6);
  Actuator act;
  act.kind = Actuator::Kind::kLag1;
  act.bandwidth_hz = 3.0;
  const ControlGains g = active ? LocalController(m, 750.0, 33.3) : ControlGains{};
  return StateMatrix(m, g, act);
}

TEST(RealEigenvaluesTest, VehicleStateMatricesAgreeWithEigenSolver) {
  // The abscissa decides stability and the critical speed: 1e-6 1/s is far
  // below anything the search resolves (0.05 mph ~ 4e-4 1/s near the
  // crossing). The two solvers differ by ~1e-7 (balancing vs none).
  for (double mph : {10.0, 60.0, 100.0, 190.0, 400.0}) {
    for (int active = 0; active < 2; ++active) {
      const Eigen::MatrixXd a = TableCarStateMatrix(mph, active != 0);
      const Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
      EXPECT_NEAR(FastSpectralAbscissa(a), es.eigenvalues().real().maxCoeff(), 1e-6)
          << mph << " " << active;
    }
  }
}

// |A P - P D| / (|A| |P|): the backward error of a pseudo-eigendecomposition.
double Residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& p, const Eigen::MatrixXd& d) {
  return (a * p - p * d).norm() / (std::max(a.norm(), 1e-300) * std::max(p.norm(), 1e-300));
}

// The eigenvalues held in a pseudo-eigenvalue matrix D.
Eigen::VectorXcd EigenvaluesOf(const Eigen::MatrixXd& d) {
  const Eigen::Index n = d.rows();
  Eigen::VectorXcd l(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double im = k + 1 < n ? d(k, k + 1) : 0.0;
    if (im != 0.0) {
      l(k) = {d(k, k), im};
      l(k + 1) = {d(k, k), -im};
      ++k;
    } else {
      l(k) = d(k, k);
    }
  }
  return l;
}

TEST(RealPseudoEigenTest, DecomposesRandomMatrices) {
  // Backward error at rounding level (1e-13 of |A| |P|, n <= 40) and the same
  // eigenvalues as Eigen::EigenSolver; unit-norm pseudo-eigenvector pairs.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 120; ++trial) {
    const int n = 1 + trial % 40;
    const Eigen::MatrixXd a = RandomMatrix(n, 1.0, &rng);
    Eigen::MatrixXd p, d;
    ASSERT_TRUE(RealPseudoEigen(a, &p, &d)) << trial;
    EXPECT_LT(Residual(a, p, d), 1e-13) << trial;
    const Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
    EXPECT_LT(MatchError(EigenvaluesOf(d), es.eigenvalues()), 1e-11 * a.norm()) << trial;
    for (int k = 0; k < n; ++k) {
      const bool pair = k + 1 < n && d(k, k + 1) != 0.0;
      const double norm = pair ? std::hypot(p.col(k).norm(), p.col(k + 1).norm()) : p.col(k).norm();
      EXPECT_NEAR(norm, 1.0, 1e-12) << trial << " " << k;
      if (pair) {
        EXPECT_GT(d(k, k + 1), 0.0);
        EXPECT_EQ(d(k + 1, k), -d(k, k + 1));
        ++k;
      }
    }
  }
}

TEST(RealPseudoEigenTest, KnownAndDefectiveSpectra) {
  // -1 +- 2j and 3: the block and the vector pair in the documented form.
  Eigen::MatrixXd a(3, 3);
  a << -1, 2, 0, -2, -1, 0, 0, 0, 3;
  Eigen::MatrixXd p, d;
  ASSERT_TRUE(RealPseudoEigen(a, &p, &d));
  Eigen::VectorXcd expect(3);
  expect << std::complex<double>(-1, 2), std::complex<double>(-1, -2), 3.0;
  EXPECT_LT(MatchError(EigenvaluesOf(d), expect), 1e-13);
  EXPECT_LT(Residual(a, p, d), 1e-15);
  // A Jordan block (defective): finite vectors, and P is (numerically)
  // singular, which the modal response's condition check turns into a direct solve.
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(4, 4);
  j.diagonal().setConstant(-2.0);
  j.diagonal(1).setOnes();
  ASSERT_TRUE(RealPseudoEigen(j, &p, &d));
  EXPECT_TRUE(p.allFinite());
  EXPECT_LT(Eigen::PartialPivLU<Eigen::MatrixXd>(p).rcond(), 1e-11);
  // Empty and 1x1.
  ASSERT_TRUE(RealPseudoEigen(Eigen::MatrixXd(0, 0), &p, &d));
  ASSERT_TRUE(RealPseudoEigen(Eigen::MatrixXd::Constant(1, 1, -4.0), &p, &d));
  EXPECT_EQ(d(0, 0), -4.0);
  EXPECT_EQ(std::abs(p(0, 0)), 1.0);
  // Non-finite input is refused.
  Eigen::MatrixXd bad = a;
  bad(1, 1) = std::nan("");
  EXPECT_FALSE(RealPseudoEigen(bad, &p, &d));
}

TEST(RealPseudoEigenTest, VehicleClosedLoopsAgreeWithEigenSolver) {
  // The balanced closed-loop matrices the modal response decomposes, passive
  // and active over speed: backward error at rounding level of |A| |P| and
  // eigenvalues as Eigen's to 1e-9 of |A| (|A| ~ 1e3 1/s).
  for (double mph : {10.0, 60.0, 100.0, 190.0}) {
    for (int active = 0; active < 2; ++active) {
      Eigen::MatrixXd a = TableCarStateMatrix(mph, active != 0);
      BalanceInPlace(&a);
      Eigen::MatrixXd p, d;
      ASSERT_TRUE(RealPseudoEigen(a, &p, &d)) << mph;
      EXPECT_LT(Residual(a, p, d), 1e-13) << mph << " " << active;
      const Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
      EXPECT_LT(MatchError(EigenvaluesOf(d), es.eigenvalues()), 1e-9 * a.norm()) << mph;
    }
  }
}

}  // namespace
}  // namespace railopt::vehicle
