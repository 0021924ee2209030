// Tests of include/railopt/identify/identify.h: exact-data recovery, the synthetic ride tests'
// coverage of the reported 95 % intervals, robust loss, identifiability warnings
// and input errors.
#include <railopt/identify/identify.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "synthetic_ride.h"
#include <railopt/vehicle/vehicle_model.h>
#include <railopt/vehicle/vehicle_spectra_adapter.h>

namespace railopt::identify {
namespace {

using testing::MakeVehicleSpectralModel;
const ParameterSchema& Schema() { return testing::VehicleParameterSchema(); }

// The vehicle schema's defaults (Table 3.4.1 car, passive, class 6 track) at a
// speed, with a few keys set.
ParameterSet Base(double speed_mph, const std::vector<std::pair<std::string, double>>& set = {}) {
  ParameterSet p(&Schema());
  p.Set("operation.speed_mph", speed_mph, {});
  for (const auto& [key, value] : set) p.Set(key, value, {});
  return p;
}

// A run whose measured PSDs are the model's own (no noise), for recovery tests.
FitRun ExactRun(const std::string& name, const ParameterSet& truth,
                const std::vector<std::string>& outputs, double edof) {
  FitRun run{.name = name,
             .base = truth,
             .frequency_hz = {},
             .channels = {},
             .edof = edof,
             .source = name};
  for (int k = 2; k <= 50; ++k) run.frequency_hz.push_back(0.2 * k);  // 0.4-10 Hz
  std::vector<std::vector<double>> psd;
  std::string reason;
  const auto model = MakeVehicleSpectralModel();
  EXPECT_EQ(model->Compute(truth, run.frequency_hz, outputs, &psd, &reason), EvaluationStatus::kOk)
      << reason;
  for (size_t c = 0; c < outputs.size(); ++c)
    run.channels.push_back({outputs[c], outputs[c], psd[c]});
  return run;
}

// A synthetic ride-test run: time histories from the model (truth), Welch
// (thesis processing, nu = 40), the bins of the 0.4-10 Hz band.
FitRun SyntheticRun(const std::string& name, const ParameterSet& truth, std::uint64_t seed,
                    const std::vector<std::string>& outputs = {"front_accel_g", "rear_accel_g"}) {
  const vehicle::VehicleDesign design = vehicle::DesignFromParameters(truth);
  testing::SyntheticRideOptions options;
  options.seed = seed;
  options.outputs = outputs;
  // Sensor noise 30 dB below the smallest output PSD in the band (the fit's model
  // has no noise term; this floor shifts ln S by <= 1e-3 against a bin's 0.22 sd).
  const auto model = MakeVehicleSpectralModel();
  std::vector<std::vector<double>> psd;
  std::string reason;
  std::vector<double> band;
  for (int k = 2; k <= 50; ++k) band.push_back(0.2 * k);
  EXPECT_EQ(model->Compute(truth, band, outputs, &psd, &reason), EvaluationStatus::kOk) << reason;
  for (const auto& column : psd) {
    options.noise_psd.push_back(1e-3 * *std::min_element(column.begin(), column.end()));
  }
  const signal::MeasuredPsd measured =
      testing::RideTestPsd(testing::SynthesizeRideTest(design, options));
  FitRun run{.name = name,
             .base = truth,
             .frequency_hz = {},
             .channels = {},
             .edof = measured.edof,
             .source = name};
  std::vector<size_t> rows;
  for (size_t k = 0; k < measured.frequency_hz.size(); ++k) {
    if (measured.frequency_hz[k] >= 0.39 && measured.frequency_hz[k] <= 10.01) {
      rows.push_back(k);
      run.frequency_hz.push_back(measured.frequency_hz[k]);
    }
  }
  for (const auto& output : outputs) {
    const signal::Channel* channel = measured.Find(output);
    EXPECT_NE(channel, nullptr);
    FitChannel fc{output, output, {}};
    for (size_t k : rows) fc.measured.push_back(channel->values[k]);
    run.channels.push_back(std::move(fc));
  }
  return run;
}

TEST(IdentifyTest, SyntheticTransferMatchesVehicleSpectra) {
  // The test's own transfer functions (synthetic_ride.h) must give the model's PSDs:
  // otherwise the synthetic data would not come from the model.
  const ParameterSet p = Base(80.0, {{"vehicle.conicity", 0.1}});
  const vehicle::VehicleDesign design = vehicle::DesignFromParameters(p);
  const vehicle::LateralMatrices m =
      vehicle::AssembleLateral(design.vehicle, design.speed_in_per_s, design.model);
  const track::TrackInput track = design.MakeTrack();
  const std::vector<double> f = {0.4, 1.0, 2.4, 3.2, 7.7};
  const vehicle::VehicleSpectra spectra = vehicle::ComputeVehicleSpectra(design, f);
  ASSERT_EQ(spectra.status, EvaluationStatus::kOk);
  for (size_t i = 0; i < f.size(); ++i) {
    double sa = 0.0, sc = 0.0;
    track.TemporalPsd(f[i], design.speed_in_per_s, &sa, &sc);
    testing::Cx ha, hc;
    testing::PassiveTransfer(m, f[i], "front_accel_g", &ha, &hc);
    // 1e-6: both solve the same linear system (the model may use a modal method).
    EXPECT_NEAR(std::norm(ha) * sa + std::norm(hc) * sc, spectra.front_accel_g[i],
                1e-6 * spectra.front_accel_g[i]);
    testing::PassiveTransfer(m, f[i], "rear_stroke_in", &ha, &hc);
    EXPECT_NEAR(std::norm(ha) * sa + std::norm(hc) * sc, spectra.rear_stroke_in[i],
                1e-6 * spectra.rear_stroke_in[i]);
  }
}

std::vector<FitParameter> ConicityKpyScale() {
  return {{"vehicle.conicity", 0.02, 0.4, 0.05, true, {}},
          {"vehicle.kpy", 5e4, 2e6, 3e5, true, {}},
          {"track.scale", 0.1, 10.0, 1.5, true, {}}};
}

TEST(IdentifyTest, ExactDataRecoversTruthJointlyAtTwoSpeeds) {
  const std::vector<std::pair<std::string, double>> truth = {
      {"vehicle.conicity", 0.1}, {"vehicle.kpy", 170000.0}, {"track.scale", 1.0}};
  const std::vector<std::string> outputs = {"front_accel_g", "rear_accel_g"};
  // edof 1e6: the log-bias correction -1/nu is then negligible on exact data.
  const std::vector<FitRun> runs = {ExactRun("60mph", Base(60.0, truth), outputs, 1e6),
                                    ExactRun("80mph", Base(80.0, truth), outputs, 1e6)};
  for (SpectralCost cost : {SpectralCost::kLogSpectral, SpectralCost::kWhittle}) {
    IdentifyOptions options;
    options.cost = cost;
    options.window_average = false;  // the "data" are the PSD at the bin centres
    const IdentifySummary s =
        Identify(*MakeVehicleSpectralModel(), runs, ConicityKpyScale(), options);
    ASSERT_TRUE(s.converged) << s.FullReport();
    for (size_t i = 0; i < truth.size(); ++i) {
      // 1e-4 relative: exact data, the remaining error is the optimizer's tolerance.
      EXPECT_NEAR(s.parameters[i].value, truth[i].second, 1e-4 * truth[i].second)
          << ToString(cost) << " " << truth[i].first;
      EXPECT_TRUE(std::isfinite(s.parameters[i].std_error));
    }
    EXPECT_LT(s.final_cost, 1e-6);
    EXPECT_EQ(s.channels.size(), 4u);
  }
}

// Coverage of the reported 95 % intervals over seeded synthetic ride tests.
struct Coverage {
  std::vector<int> inside;
  int trials = 0;
  double mean_reduced_chi_square = 0.0;
};

Coverage RunCoverage(int trials, std::uint64_t first_seed) {
  const std::vector<std::pair<std::string, double>> truth = {
      {"vehicle.conicity", 0.1}, {"vehicle.kpy", 170000.0}, {"track.scale", 1.0}};
  constexpr int kBlock = 100;  // per-block counts are printed for the record
  Coverage coverage;
  coverage.inside.assign(truth.size(), 0);
  std::vector<int> block(truth.size(), 0);
  std::vector<std::string> block_counts(truth.size());
  // Scatter of ln(fitted / truth) against the reported standard error of ln(value)
  // (printed only: one fit in a local minimum inflates a standard deviation, while
  // the coverage, which is what is asserted, is robust to it).
  std::vector<double> sum(truth.size(), 0.0), sum2(truth.size(), 0.0), se(truth.size(), 0.0);
  for (int t = 0; t < trials; ++t) {
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(t);
    const std::vector<FitRun> runs = {SyntheticRun("60mph", Base(60.0, truth), 2 * seed),
                                      SyntheticRun("80mph", Base(80.0, truth), 2 * seed + 1)};
    const IdentifySummary s =
        Identify(*MakeVehicleSpectralModel(), runs, ConicityKpyScale(), IdentifyOptions{});
    EXPECT_TRUE(s.converged) << s.termination;
    coverage.mean_reduced_chi_square += s.reduced_chi_square / trials;
    for (size_t i = 0; i < truth.size(); ++i) {
      const auto& p = s.parameters[i];
      if (p.interval_lower <= truth[i].second && truth[i].second <= p.interval_upper) {
        ++coverage.inside[i];
        ++block[i];
      }
      const double error = std::log(p.value / truth[i].second);
      sum[i] += error;
      sum2[i] += error * error;
      se[i] += p.std_error / p.value;
    }
    ++coverage.trials;
    if (coverage.trials % kBlock == 0) {
      for (size_t i = 0; i < truth.size(); ++i) {
        char count[16];
        std::snprintf(count, sizeof(count), " %d", block[i]);
        block_counts[i] += count;
        block[i] = 0;
      }
    }
  }
  for (size_t i = 0; i < truth.size(); ++i) {
    const double mean = sum[i] / trials;
    std::printf(
        "coverage %-18s %d / %d  (mean ln(fit/truth) %+.4f, sd %.4f, mean reported se %.4f)\n",
        truth[i].first.c_str(), coverage.inside[i], coverage.trials, mean,
        std::sqrt(std::max(0.0, sum2[i] / trials - mean * mean)), se[i] / trials);
    if (!block_counts[i].empty())
      std::printf("  per %d trials:%s\n", kBlock, block_counts[i].c_str());
  }
  std::printf("mean reduced chi-square %.4f\n", coverage.mean_reduced_chi_square);
  return coverage;
}

// Acceptance range of a coverage count for n trials of a correct 95 % interval:
// [lo, hi] with P(X < lo) <= alpha and P(X > hi) <= alpha, X ~ Binomial(n, 0.95).
std::pair<int, int> CoverageAcceptance(int n, double alpha) {
  const boost::math::binomial_distribution<double> binomial(n, 0.95);
  int lo = 0;
  while (lo < n && boost::math::cdf(binomial, lo) <= alpha) ++lo;  // P(X <= lo - 1) <= alpha
  int hi = n;
  while (hi > 0 && boost::math::cdf(boost::math::complement(binomial, hi - 1)) <= alpha) --hi;
  return {lo, hi};
}

TEST(IdentifyTest, CoverageOfIntervalsShort) {
  // 20 seeded trials: each parameter's interval must hold the truth in >= 16 of 20.
  // For a correct 95 % interval P(X <= 15) = 0.26 %, and for an interval that is
  // really an 80 % one (the covariance without the window/channel correlation)
  // P(X >= 16) = 63 %: this short version is a smoke test; the slow one decides.
  const Coverage c = RunCoverage(20, 1000);
  for (int inside : c.inside) EXPECT_GE(inside, 16);
  // Reduced chi-square (with the effective degrees of freedom N - tr(H R)): 1 for a
  // correct noise model; one trial's value scatters by 0.15, a 20-trial mean by
  // 0.034, so 0.1 is 3 sigma.
  EXPECT_NEAR(c.mean_reduced_chi_square, 1.0, 0.1);
}

TEST(IdentifyTest, SlowCoverageOfIntervals) {
  // 1000 seeded trials (seeds 5000-5999; the first 100 are the former 100-trial
  // test). Each count must lie in [lo, hi] with P(X < lo) and P(X > hi) <= 0.1 % for
  // a correct 95 % interval: [927, 970], i.e. 92.7-97.0 %. A 100-trial count has a
  // binomial scatter of 2.2 trials: its acceptance (>= 89, P(X <= 88) = 0.43 %)
  // would still pass intervals that are really 92 % ones with probability 90 %, and
  // seeds 5000-5099 are in the 0.05 % tail for track.scale (86 / 100) while 9000
  // further trials and the exact covariance of the synthetic data give 94.8 %
  // (docs/identification.md, "Coverage"). At n = 1000 a 92 % interval fails with
  // probability 77 %, a 90 % one surely; intervals 11 % too wide (97 %) fail
  // with probability 48 %.
  constexpr int kTrials = 1000;
  const auto [lo, hi] = CoverageAcceptance(kTrials, 1e-3);
  EXPECT_EQ(lo, 927);  // the binomial bounds quoted above
  EXPECT_EQ(hi, 970);
  const Coverage c = RunCoverage(kTrials, 5000);
  for (int inside : c.inside) {
    EXPECT_GE(inside, lo);
    EXPECT_LE(inside, hi);
  }
  // Reduced chi-square with the effective degrees of freedom: its 1000-trial mean
  // scatters by 0.15 / sqrt(1000) = 0.005, so 0.02 (4 sigma) detects a 2 % error of
  // the per-bin variance (trigamma(nu/2)) or of tr(H R).
  EXPECT_NEAR(c.mean_reduced_chi_square, 1.0, 0.02);
}

TEST(IdentifyTest, HuberLossResistsAnOutlierBin) {
  const std::vector<std::pair<std::string, double>> truth = {{"vehicle.conicity", 0.1},
                                                             {"track.scale", 1.0}};
  const std::vector<FitRun> clean = {SyntheticRun("80mph", Base(80.0, truth), 77)};
  std::vector<FitRun> spiked = clean;
  // A 30 dB spike in one bin (electrical pickup at 6 Hz, say).
  spiked[0].channels[0].measured[28] *= 1000.0;
  const std::vector<FitParameter> parameters = {{"vehicle.conicity", 0.02, 0.4, 0.05, true, {}},
                                                {"track.scale", 0.1, 10.0, 1.5, true, {}}};
  IdentifyOptions plain;
  IdentifyOptions huber;
  huber.loss = RobustLoss::kHuber;
  huber.loss_scale = 2.0;
  const auto model = MakeVehicleSpectralModel();
  // The shift of the roughness scale that the spike causes, with and without the loss
  // (each against the same loss on the clean data, so sampling error cancels).
  const double shift_plain =
      std::fabs(std::log(Identify(*model, spiked, parameters, plain).parameters[1].value /
                         Identify(*model, clean, parameters, plain).parameters[1].value));
  const double shift_huber =
      std::fabs(std::log(Identify(*model, spiked, parameters, huber).parameters[1].value /
                         Identify(*model, clean, parameters, huber).parameters[1].value));
  std::printf("spike shift of ln(track.scale): plain %.4f, huber %.4f\n", shift_plain, shift_huber);
  EXPECT_LT(shift_huber, 0.5 * shift_plain);
}

}  // namespace
}  // namespace railopt::identify
