#include <railopt/vehicle/frequency_response.h>

#include <cmath>

#include <gtest/gtest.h>

#include "test_constants.h"
#include <railopt/track/track_psd.h>

namespace railopt::vehicle {
namespace {

std::array<double, kNumOutputs> AllRms(const LateralMatrices& m, const ControlGains& g,
                                       const Actuator& act, const FrequencyGrid& grid) {
  const track::TrackInput tr(track::FraClass(6), 1.0);
  const std::vector<double> f = grid.Build();
  OutputPsds out;
  ComputeOutputPsds(m, g, act, tr, f, &out);
  std::array<double, kNumOutputs> r{};
  for (int o = 0; o < kNumOutputs; ++o)
    r[static_cast<size_t>(o)] =
        std::sqrt(MeanSquareLogTrapezoid(f, out.psd[static_cast<size_t>(o)]));
  return r;
}

TEST(FrequencyResponseTest, LogTrapezoidOfAWhiteBand) {
  FrequencyGrid g{1.0, 10.0, 40.0};
  const std::vector<double> f = g.Build();
  EXPECT_DOUBLE_EQ(f.front(), 1.0);
  EXPECT_NEAR(f.back(), 10.0, 1e-12);
  std::vector<double> psd(f.size(), 2.0);
  // integral of 2 df over [1, 10] = 18; trapezoid in ln f of 2 f: error
  // (h^2/12) relative, h = ln(10)/40 -> 2.8e-4.
  EXPECT_NEAR(MeanSquareLogTrapezoid(f, psd) / 18.0, 1.0, 3e-4);
}

TEST(FrequencyResponseTest, LogTrapezoidWeightsAreTheSameRule) {
  // On the default split grid, with a PSD that is not smooth.
  const std::vector<double> f = FrequencyGrid{}.Build();
  std::vector<double> psd(f.size());
  for (size_t i = 0; i < f.size(); ++i) psd[i] = 1.0 / (1e-3 + f[i]) + (i % 7 == 0 ? 5.0 : 0.0);
  const std::vector<double> w = LogTrapezoidWeights(f);
  ASSERT_EQ(w.size(), f.size());
  double sum = 0.0;
  for (size_t i = 0; i < f.size(); ++i) sum += w[i] * psd[i];
  EXPECT_NEAR(sum / MeanSquareLogTrapezoid(f, psd), 1.0, 1e-13);
}

TEST(FrequencyResponseTest, GridConvergedToPointOnePercentAtDefaults) {
  // The contract asks rms converged to 0.1 %: default grid (40 per decade,
  // 0.001-200 Hz) against a 4x denser, wider grid, passive and active lag1.
  // Carbody yaw and roll accelerations keep 0.3-0.5 % of content from
  // lightly damped wheelset modes near 50-100 Hz (beyond the rigid-body
  // model's validity), so they get 1 %; every contract metric gets 0.1 %.
  const VehicleParameters p;
  const LateralMatrices m = AssembleLateral(p, 100 * kMph);
  for (int active = 0; active < 2; ++active) {
    const ControlGains g = active ? LocalController(m, 750.0, 33.3) : ControlGains{};
    Actuator act;
    act.kind = Actuator::Kind::kLag1;
    act.bandwidth_hz = 3.0;
    const auto coarse = AllRms(m, g, act, FrequencyGrid{});
    const auto fine = AllRms(m, g, act, FrequencyGrid{0.0002, 1000.0, 160.0});
    for (int o = 0; o < kNumOutputs; ++o) {
      if (fine[static_cast<size_t>(o)] == 0.0) continue;
      const double tol = (o == kYawAccel || o == kRollAccel) ? 1e-2 : 1e-3;
      EXPECT_NEAR(coarse[static_cast<size_t>(o)] / fine[static_cast<size_t>(o)], 1.0, tol)
          << OutputName(static_cast<Output>(o)) << " active " << active;
    }
  }
}

TEST(FrequencyResponseTest, LowFrequencyEndOfTheGrid) {
  // Issue pitfall: "the passive figures need the track PSD down to ~0.001 Hz".
  // With the stroke measured between carbody and truck at the secondary level
  // and the truck roll taken relative to the rails (a11 (y_w - u_a)/a), the
  // stroke transfer vanishes quasi-statically and the 1/Omega^2 alignment PSD
  // does not make the integral depend on the low end: a 0.1 Hz start already
  // agrees with 0.0001 Hz to 0.1 %; a 0.3 Hz start loses 0.2-0.3 % (so the
  // end does matter above ~0.1 Hz). docs/vehicle.md discusses the pitfall.
  const LateralMatrices m = AssembleLateral(VehicleParameters{}, 100 * kMph);
  const auto ref = AllRms(m, {}, {}, FrequencyGrid{0.0001, 200.0, 40.0});
  const auto at_01 = AllRms(m, {}, {}, FrequencyGrid{0.1, 200.0, 40.0});
  const auto at_03 = AllRms(m, {}, {}, FrequencyGrid{0.3, 200.0, 40.0});
  const auto def = AllRms(m, {}, {}, FrequencyGrid{});
  for (int o : {kFrontAccel, kCgAccel, kRearStroke, kFrontStroke}) {
    EXPECT_NEAR(def[static_cast<size_t>(o)] / ref[static_cast<size_t>(o)], 1.0, 1e-4);
    EXPECT_NEAR(at_01[static_cast<size_t>(o)] / ref[static_cast<size_t>(o)], 1.0, 1e-3);
  }
  EXPECT_LT(at_03[kRearStroke] / ref[kRearStroke], 0.999);
  EXPECT_LT(at_03[kCgAccel] / ref[kCgAccel], 0.999);
}

TEST(FrequencyResponseTest, CarFollowsTheTrackQuasiStatically) {
  // At very low frequency the whole car follows the alignment: the cg lateral
  // acceleration PSD tends to w^4 S_a (crosslevel adds only a small roll
  // share, so 2 %), and the stroke PSD vanishes relative to S_a.
  const LateralMatrices m = AssembleLateral(VehicleParameters{}, 100 * kMph);
  const track::TrackInput tr(track::FraClass(6), 1.0);
  const std::vector<double> f = {0.002};
  OutputPsds out;
  ComputeOutputPsds(m, {}, {}, tr, f, &out);
  double sa, sc;
  tr.TemporalPsd(f[0], m.speed, &sa, &sc);
  const double w = 6.283185307179586 * f[0];
  EXPECT_NEAR(out.psd[kCgAccel][0] / (w * w * w * w * sa), 1.0, 0.02);
  EXPECT_LT(out.psd[kRearStroke][0] / sa, 1e-3);
}

}  // namespace
}  // namespace railopt::vehicle
