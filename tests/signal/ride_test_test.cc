#include <railopt/signal/ride_test.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_util.h"
#include <railopt/core/units.h>
#include <railopt/ride/iso2631.h>
#include <railopt/ride/sperling.h>

namespace railopt::signal {
namespace {

using units::kPi;
constexpr double kG = 9.80665;  // m/s^2

// A record at fs of the given channels ("name_unit" -> samples), lines from 2.
TimeHistory Record(double fs, const std::vector<std::pair<std::string, std::vector<double>>>& ch) {
  TimeHistory h;
  h.source = "run.csv";
  h.header_line = 1;
  h.sample_rate_hz = fs;
  const size_t n = ch.front().second.size();
  for (size_t i = 0; i < n; ++i) {
    h.time_s.push_back(static_cast<double>(i) / fs);
    h.lines.push_back(static_cast<int>(i) + 2);
  }
  int index = 2;
  for (const auto& [name, values] : ch) {
    std::string error;
    h.channels.push_back(Channel{*SplitColumnName(name, &error), index++, values});
  }
  return h;
}

std::vector<double> Tone(size_t n, double fs, double amplitude, double f) {
  std::vector<double> x(n);
  for (size_t i = 0; i < n; ++i)
    x[i] = amplitude * std::sin(2 * kPi * f * static_cast<double>(i) / fs);
  return x;
}

TEST(RideTestTest, NmvOfASteadyToneIsSixTimesItsWeightedRms) {
  // A 1 Hz lateral tone of 0.01 g for 5 minutes: every 5 s block but the first
  // (the filter's start-up) has the Wd rms 0.01 g x 1.011 / sqrt 2, so the
  // type-7 95th percentile of the 60 blocks is that value.
  const TimeHistory h = Record(200.0, {{"front_accel_g", Tone(60000, 200.0, 0.01, 1.0)}});
  const RideTestAnalysis a = AnalyzeRideTest(h, RideTestOptions{});
  ASSERT_EQ(a.channels.size(), 1u);
  ASSERT_TRUE(a.channels[0].indices.has_value());
  const ComfortIndices& ix = *a.channels[0].indices;
  const double weighted =
      0.01 * kG * ride::WeightingMagnitude(ride::Weighting::kWd, 1.0) / std::sqrt(2.0);
  EXPECT_EQ(ix.window_rms_m_s2.size(), 60u);
  EXPECT_NEAR(ix.nmv, 6.0 * weighted, 1e-3 * 6.0 * weighted);
  EXPECT_NEAR(ix.wd_rms_m_s2, weighted, 2e-3 * weighted);
}

TEST(RideTestTest, SperlingOfAToneMatchesTheClassicFormula) {
  const double f = 1.5, amplitude_g = 0.02;
  const TimeHistory h = Record(200.0, {{"front_accel_g", Tone(40000, 200.0, amplitude_g, f)}});
  const RideTestAnalysis a = AnalyzeRideTest(h, RideTestOptions{});
  const double cm_s2 = amplitude_g * kG * 100.0;
  const double expected = ride::SperlingWzSine(cm_s2, f, ride::SperlingDirection::kLateral);
  EXPECT_NEAR(a.channels[0].indices->sperling_wz, expected, 0.005 * expected);
}

TEST(RideTestTest, RmsPerChannelAgreesWithTheTimeDomainAndKeepsTheUnit) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> accel(60000), stroke(60000);
  for (size_t i = 0; i < accel.size(); ++i) {
    accel[i] = 0.02 * normal(rng);
    stroke[i] = 0.3 * normal(rng) + 1.0;
  }
  const TimeHistory h = Record(200.0, {{"front_accel_g", accel}, {"string_pot_in", stroke}});
  const RideTestAnalysis a = AnalyzeRideTest(h, RideTestOptions{});
  ASSERT_EQ(a.channels.size(), 2u);
  EXPECT_NEAR(a.channels[0].rms.rms / TimeDomainRms(accel), 1.0, 0.01);
  EXPECT_NEAR(a.channels[1].rms.rms / TimeDomainRms(stroke), 1.0, 0.01);
  EXPECT_TRUE(a.channels[0].indices.has_value());
  EXPECT_FALSE(a.channels[1].indices.has_value());  // a length: no comfort index
  EXPECT_EQ(a.channels[1].psd.unit, "in");
  // 0.5-80 Hz bands (the top one ends below Nyquist), band edges contiguous.
  EXPECT_NEAR(a.channels[0].rms.third_octave.front().center_hz, 0.5, 0.02);
  EXPECT_LT(a.channels[0].rms.third_octave.back().upper_hz, 100.0);
  // The band is the chi-square one: nu = 36 K^2 / (19 K - 1) for Hann at 50 %.
  const double k = static_cast<double>(a.plan.segments);
  EXPECT_NEAR(a.plan.edof, 36 * k * k / (19 * k - 1), 0.01 * a.plan.edof);
  EXPECT_LT(a.channels[0].band.lower[10], a.channels[0].psd.psd[10]);
  EXPECT_GT(a.channels[0].band.upper[10], a.channels[0].psd.psd[10]);
}

TEST(RideTestTest, TooShortRecordNamesTheLastLineAndTheTimeColumn) {
  const TimeHistory h = Record(200.0, {{"front_accel_g", Tone(999, 200.0, 0.01, 1.0)}});
  testing::ExpectCsvError([&] { AnalyzeRideTest(h, RideTestOptions{}); }, "run.csv", 1000, 1,
                          "too short for the requested resolution");
  // Long enough for one Welch segment but not for a 5 s N_MV block.
  const TimeHistory short_nmv = Record(200.0, {{"front_accel_g", Tone(900, 200.0, 0.01, 1.0)}});
  RideTestOptions coarse;
  coarse.welch.resolution_hz = 1.0;
  testing::ExpectCsvError([&] { AnalyzeRideTest(short_nmv, coarse); }, "run.csv", 901, 1,
                          "needs at least one 5 s block");
  coarse.en12299 = false;
  EXPECT_NO_THROW(AnalyzeRideTest(short_nmv, coarse));
}

}  // namespace
}  // namespace railopt::signal
