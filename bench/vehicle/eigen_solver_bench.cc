// The hand-written Francis QR (real_eigenvalues.h) against LAPACK on the
// thesis designs' closed loops at 100 mph: the passive car (30 states), the
// local controller with a 3 Hz lag1 actuator (32) and with the pneumatic
// actuators (34: Table 4.5.1's design with a 20 Hz valve, at N = 1). Eigenvalues only, as the
// stability checks and the critical speed use them (LAPACK: dgebal + dgehrd +
// dhseqr('E'), and dgeev('N', 'N')), and with right eigenvectors, as the modal
// response's decomposition (balancing + RealPseudoEigen; LAPACK: dgeev('N',
// 'V'), which balances too). Results: results/eigen-solver.md.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include <railopt/core/units.h>
#include <railopt/vehicle/pneumatic_car.h>
#include <railopt/vehicle/real_eigenvalues.h>
#include <railopt/vehicle/vehicle_model.h>

extern "C" {  // Fortran LAPACK (liblapack-dev), column-major, by reference
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
            double* wr, double* wi, double* vl, const int* ldvl, double* vr, const int* ldvr,
            double* work, const int* lwork, int* info);
void dgebal_(const char* job, const int* n, double* a, const int* lda, int* ilo, int* ihi,
             double* scale, int* info);
void dgehrd_(const int* n, const int* ilo, const int* ihi, double* a, const int* lda, double* tau,
             double* work, const int* lwork, int* info);
void dhseqr_(const char* job, const char* compz, const int* n, const int* ilo, const int* ihi,
             double* h, const int* ldh, double* wr, double* wi, double* z, const int* ldz,
             double* work, const int* lwork, int* info);
}

namespace railopt::vehicle {
namespace {

Eigen::MatrixXd ClosedLoopOf(const VehicleDesign& d) {
  const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
  return StateMatrix(m, d.Gains(m), d.actuator);
}

// 0: passive, 1: lag1 3 Hz, 2: pneumatic (the thesis designs).
Eigen::MatrixXd DesignMatrix(int which) {
  VehicleDesign d;
  if (which == 1) {
    d.local_control = true;
    d.actuator.kind = Actuator::Kind::kLag1;
    d.actuator.bandwidth_hz = 3.0;
  } else if (which == 2) {
    VehicleModel model;
    ParameterSet ps(&model.schema());
    const SourceLocation here{"<bench>", 1};
    ps.Set("control.law", std::string("local"), here);
    ps.Set("actuator.dynamics", std::string("pneumatic"), here);
    ps.Set("valve.bandwidth_hz", 20.0, here);  // a spool state per truck: 34 states
    d = DesignFromParameters(ps);
    d.actuator = VehicleActuatorOf(*d.pneumatic, 1.0);
  }
  return ClosedLoopOf(d);
}

void Label(benchmark::State& state, const Eigen::MatrixXd& a) {
  state.counters["states"] = static_cast<double>(a.rows());
}

void BM_EigenvaluesHandWritten(benchmark::State& state) {
  const Eigen::MatrixXd a = DesignMatrix(static_cast<int>(state.range(0)));
  Eigen::VectorXcd lambda;
  for (auto _ : state) {
    Eigen::MatrixXd work = a;
    benchmark::DoNotOptimize(RealEigenvalues(&work, &lambda));
  }
  Label(state, a);
}
BENCHMARK(BM_EigenvaluesHandWritten)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

void BM_EigenvaluesLapackDhseqr(benchmark::State& state) {
  const Eigen::MatrixXd a = DesignMatrix(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(a.rows()), lwork = 64 * n, one = 1;
  std::vector<double> wr(n), wi(n), scale(n), tau(n), work(lwork);
  for (auto _ : state) {
    Eigen::MatrixXd h = a;
    int ilo = 0, ihi = 0, info = 0;
    dgebal_("B", &n, h.data(), &n, &ilo, &ihi, scale.data(), &info);
    dgehrd_(&n, &ilo, &ihi, h.data(), &n, tau.data(), work.data(), &lwork, &info);
    dhseqr_("E", "N", &n, &ilo, &ihi, h.data(), &n, wr.data(), wi.data(), nullptr, &one,
            work.data(), &lwork, &info);
    benchmark::DoNotOptimize(wr.data());
  }
  Label(state, a);
}
BENCHMARK(BM_EigenvaluesLapackDhseqr)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// dgeev on the design's matrix, with right eigenvectors when `jobvr` is "V".
void Dgeev(benchmark::State& state, const char* jobvr) {
  const Eigen::MatrixXd a = DesignMatrix(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(a.rows()), lwork = 64 * n, one = 1;
  std::vector<double> wr(n), wi(n), work(lwork);
  Eigen::MatrixXd vr(n, n);
  for (auto _ : state) {
    Eigen::MatrixXd h = a;
    int info = 0;
    dgeev_("N", jobvr, &n, h.data(), &n, wr.data(), wi.data(), nullptr, &one, vr.data(), &n,
           work.data(), &lwork, &info);
    benchmark::DoNotOptimize(wr.data());
  }
  Label(state, a);
}

void BM_EigenvaluesLapackDgeev(benchmark::State& state) { Dgeev(state, "N"); }
BENCHMARK(BM_EigenvaluesLapackDgeev)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// As ModalResponse's decomposition (modal_response_build.cc): balance, then
// the real pseudo-eigenvectors.
void BM_EigenvectorsHandWritten(benchmark::State& state) {
  const Eigen::MatrixXd a = DesignMatrix(static_cast<int>(state.range(0)));
  Eigen::MatrixXd p, d;
  for (auto _ : state) {
    Eigen::MatrixXd balanced = a;
    BalanceInPlace(&balanced);
    benchmark::DoNotOptimize(RealPseudoEigen(balanced, &p, &d));
  }
  Label(state, a);
}
BENCHMARK(BM_EigenvectorsHandWritten)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

void BM_EigenvectorsLapackDgeev(benchmark::State& state) { Dgeev(state, "V"); }
BENCHMARK(BM_EigenvectorsLapackDgeev)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace railopt::vehicle

BENCHMARK_MAIN();
