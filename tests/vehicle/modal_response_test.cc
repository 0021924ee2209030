// The fast path (modal superposition from one eigendecomposition) against the
// reference direct solve of eq 3.4.5 at every frequency, on several designs:
// passive, ideal actuator, first- and second-order lags, the printed
// (non-causal) eq 3.4.5 form, high gains, the Table 2.4.1 car, and a measured
// actuator (which has no state-space form and must take the direct path).
#include <railopt/vehicle/modal_response.h>

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "table_2_4_1.h"

#include "test_constants.h"
#include <railopt/track/track_psd.h>
#include <railopt/vehicle/frequency_response.h>
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {
namespace {

struct Case {
  std::string name;
  VehicleParameters p;
  double mph = 100.0;
  bool active = true;
  double cv = 750.0, ca = 33.3;  // 9000 lb-s/ft, 400 lb-s^2/ft
  Actuator act;
};

std::vector<Case> Cases() {
  std::vector<Case> cs;
  Case c;
  c.name = "passive";
  c.active = false;
  cs.push_back(c);
  c.active = true;
  c.name = "ideal";
  cs.push_back(c);
  c.name = "lag1 3 Hz";
  c.act.kind = Actuator::Kind::kLag1;
  c.act.bandwidth_hz = 3.0;
  cs.push_back(c);
  c.name = "lag1 20 Hz, 150 mph";
  c.act.bandwidth_hz = 20.0;
  c.mph = 150.0;
  cs.push_back(c);
  c.mph = 100.0;
  c.name = "lag2 5 Hz xi 0.4";
  c.act.kind = Actuator::Kind::kLag2;
  c.act.bandwidth_hz = 5.0;
  c.act.damping_ratio = 0.4;
  cs.push_back(c);
  c.name = "lag1 5 Hz, printed eq 3.4.5 (acceleration feedback unlagged)";
  c.act = Actuator{};
  c.act.kind = Actuator::Kind::kLag1;
  c.act.bandwidth_hz = 5.0;
  c.act.lag_acceleration_feedback = false;
  cs.push_back(c);
  c.name = "ideal, gains 12000/1000";
  c.act = Actuator{};
  c.cv = 1000.0;
  c.ca = 1000.0 / 12.0;
  cs.push_back(c);
  c.name = "Table 2.4.1 car passive 60 mph";
  c.p = Table241();
  c.mph = 60.0;
  c.active = false;
  cs.push_back(c);
  return cs;
}

TEST(ModalResponseTest, SameSpectraAsTheDirectSolve) {
  const track::TrackInput track(track::FraClass(6), 1.0);
  const std::vector<double> f = FrequencyGrid{}.Build();
  for (const Case& c : Cases()) {
    const LateralMatrices m = AssembleLateral(c.p, c.mph * kMph);
    const ControlGains g = c.active ? LocalController(m, c.cv, c.ca) : ControlGains{};
    OutputPsds fast, direct;
    ComputeOutputPsds(m, g, c.act, track, f, &fast, ResponseMethod::kAuto);
    ComputeOutputPsds(m, g, c.act, track, f, &direct, ResponseMethod::kDirect);
    ASSERT_TRUE(fast.modal) << c.name;
    ASSERT_FALSE(direct.modal);
    for (int o = 0; o < kNumOutputs; ++o) {
      const auto& pf = fast.psd[static_cast<size_t>(o)];
      const auto& pd = direct.psd[static_cast<size_t>(o)];
      double peak = 0.0;
      for (double v : pd) peak = std::max(peak, v);
      if (peak == 0.0) {  // no actuator force on a passive car
        for (double v : pf) EXPECT_EQ(v, 0.0) << c.name;
        continue;
      }
      // Pointwise to 1e-7 of the spectrum's peak (rounding: the modal sum
      // carries cond(P) * eps, the direct solve cond(Z) * eps), and the mean
      // square to 1e-6 relative: far inside the 0.1 % the brief allows.
      for (size_t i = 0; i < f.size(); ++i)
        ASSERT_NEAR(pf[i], pd[i], 1e-7 * peak + 1e-9 * pd[i])
            << c.name << " " << OutputName(static_cast<Output>(o)) << " f=" << f[i];
      EXPECT_NEAR(MeanSquareLogTrapezoid(f, pf) / MeanSquareLogTrapezoid(f, pd), 1.0, 1e-6)
          << c.name << " " << OutputName(static_cast<Output>(o));
    }
  }
}

TEST(ModalResponseTest, AbscissaAgreesWithTheEigenvalueOnlySolver) {
  for (const Case& c : Cases()) {
    const LateralMatrices m = AssembleLateral(c.p, c.mph * kMph);
    const ControlGains g = c.active ? LocalController(m, c.cv, c.ca) : ControlGains{};
    const ClosedLoop cl = BuildClosedLoop(m, g, c.act);
    const ModalResponse modal(m, cl);
    ASSERT_TRUE(modal.ok()) << c.name << " rcond " << modal.rcond();
    // 1e-6 1/s: eigenvalue rounding (||A|| ~ 1e7 times eps times the
    // eigenvalue condition); 0.05 mph of speed moves the abscissa ~4e-4 1/s.
    EXPECT_NEAR(modal.spectral_abscissa(), SpectralAbscissa(cl.a), 1e-6) << c.name;
    EXPECT_EQ(cl.a, StateMatrix(m, g, c.act));
  }
}

TEST(ModalResponseTest, MeasuredActuatorTakesTheDirectPathAndMatchesItsLag) {
  // A measured actuator tabulated from a 3 Hz first-order lag: no state-space
  // form, so the direct solve is used; it must agree with the modal solution
  // of the rational lag to the table's interpolation error (0.3 %, 200 rows
  // over 0.01-1000 Hz, linear in log f).
  Actuator lag;
  lag.kind = Actuator::Kind::kLag1;
  lag.bandwidth_hz = 3.0;
  Actuator measured;
  measured.kind = Actuator::Kind::kMeasured;
  for (int i = 0; i < 200; ++i) {
    const double fh = 0.01 * std::pow(10.0, 5.0 * i / 199.0);
    const std::complex<double> h = lag.Response(6.283185307179586 * fh);
    measured.table_hz.push_back(fh);
    measured.table_magnitude.push_back(std::abs(h));
    measured.table_phase_rad.push_back(std::arg(h));
  }
  const track::TrackInput track(track::FraClass(6), 1.0);
  const std::vector<double> f = FrequencyGrid{}.Build();
  const LateralMatrices m = AssembleLateral(VehicleParameters{}, 100 * kMph);
  const ControlGains g = LocalController(m, 750.0, 33.3);
  OutputPsds a, b;
  ComputeOutputPsds(m, g, measured, track, f, &a);
  ComputeOutputPsds(m, g, lag, track, f, &b);
  EXPECT_FALSE(a.modal);
  EXPECT_TRUE(b.modal);
  for (int o : {kFrontAccel, kRearStroke, kFrontForce, kFrontStrokeRate}) {
    EXPECT_NEAR(MeanSquareLogTrapezoid(f, a.psd[static_cast<size_t>(o)]) /
                    MeanSquareLogTrapezoid(f, b.psd[static_cast<size_t>(o)]),
                1.0, 3e-3)
        << OutputName(static_cast<Output>(o));
  }
}

TEST(ModalResponseTest, VehicleMetricsUseTheModalPathAndMatchTheDirectRms) {
  VehicleDesign d;
  d.local_control = true;
  d.actuator.kind = Actuator::Kind::kLag1;
  d.actuator.bandwidth_hz = 3.0;
  d.compute_critical_speed = false;
  const std::vector<double> f = d.grid.Build();
  const VehicleSpectra s = ComputeVehicleSpectra(d, f);
  ASSERT_EQ(s.status, EvaluationStatus::kOk);
  const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s);
  OutputPsds direct;
  ComputeOutputPsds(m, d.Gains(m), d.actuator, d.MakeTrack(), f, &direct, ResponseMethod::kDirect);
  EXPECT_NEAR(MeanSquareLogTrapezoid(f, s.rear_stroke_in) /
                  MeanSquareLogTrapezoid(f, direct.psd[kRearStroke]),
              1.0, 1e-6);
  EXPECT_NEAR(MeanSquareLogTrapezoid(f, s.front_actuator_force_lb) /
                  (0.25 * MeanSquareLogTrapezoid(f, direct.psd[kFrontForce])),
              1.0, 1e-6);
}

}  // namespace
}  // namespace railopt::vehicle
