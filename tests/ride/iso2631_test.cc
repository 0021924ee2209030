#include <railopt/ride/iso2631.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <railopt/core/units.h>

namespace railopt::ride {
namespace {

constexpr double kPi = std::numbers::pi;
using units::kInchesPerMeter;

double Centre(int n) { return std::pow(10.0, n / 10.0); }

// ISO 8041-1:2017 Annex B design-goal weighting factors, 4 significant figures,
// at the exact 1/3-octave centres 10^(n/10) (Tables B.1 Wb, B.2 Wc, B.3 Wd,
// B.8 Wk), as transcribed in the phonometry project's reference data
// (jmrplens/phonometry, tests/reference_data/vibration.py, checked there
// against the printed dB column). Every other band from 0.1 to 400 Hz.
struct Factor {
  int n;
  double wb, wc, wd, wk;
};
const std::vector<Factor> kIso8041AnnexB = {
    {-10, 0.02494, 0.06238, 0.06242, 0.03121},
    {-8, 0.06198, 0.1551, 0.1553, 0.07756},
    {-6, 0.1464, 0.3669, 0.3682, 0.1832},
    {-4, 0.28, 0.7042, 0.7097, 0.3504},
    {-3, 0.3347, 0.8442, 0.854, 0.4188},
    {-2, 0.3666, 0.9292, 0.9443, 0.4588},
    {-1, 0.3808, 0.9716, 0.9914, 0.4767},
    {0, 0.3853, 0.991, 1.011, 0.4825},
    {1, 0.3864, 1.0, 1.007, 0.4846},
    {2, 0.3916, 1.006, 0.9707, 0.4935},
    {3, 0.4168, 1.012, 0.8913, 0.5308},
    {4, 0.496, 1.017, 0.7733, 0.6335},
    {5, 0.6653, 1.023, 0.6398, 0.8071},
    {6, 0.885, 1.024, 0.5143, 0.9648},
    {7, 1.026, 1.013, 0.4081, 1.039},
    {8, 1.054, 0.9739, 0.3226, 1.054},
    {9, 1.026, 0.8941, 0.255, 1.037},
    {10, 0.9745, 0.7762, 0.2017, 0.9884},
    {11, 0.9042, 0.6425, 0.1597, 0.8989},
    {12, 0.8144, 0.5166, 0.1266, 0.7743},
    {14, 0.5973, 0.3236, 0.07958, 0.5103},
    {16, 0.395, 0.2002, 0.04965, 0.316},
    {18, 0.2389, 0.1182, 0.02946, 0.1857},
    {19, 0.1734, 0.08538, 0.0213, 0.1339},
    {20, 0.1154, 0.05665, 0.01414, 0.08873},
    {22, 0.03818, 0.01868, 0.004668, 0.02922},
    {24, 0.0102, 0.004987, 0.001246, 0.007795},
    {26, 0.002591, 0.001266, 0.0003164, 0.001978},
};

// Agreement to the table's rounding: half a unit in the 4th significant figure
// is at most 0.05 % relative (at a leading 1); 0.06 % leaves room for the
// double rounding of the transcription.
constexpr double kFourFigureTolerance = 6e-4;

TEST(WeightingTest, MatchesIso8041AnnexBFactorsToTheirFourFigures) {
  for (const Factor& r : kIso8041AnnexB) {
    const double f = Centre(r.n);
    EXPECT_NEAR(WeightingMagnitude(Weighting::kWb, f), r.wb, kFourFigureTolerance * r.wb) << f;
    EXPECT_NEAR(WeightingMagnitude(Weighting::kWc, f), r.wc, kFourFigureTolerance * r.wc) << f;
    EXPECT_NEAR(WeightingMagnitude(Weighting::kWd, f), r.wd, kFourFigureTolerance * r.wd) << f;
    EXPECT_NEAR(WeightingMagnitude(Weighting::kWk, f), r.wk, kFourFigureTolerance * r.wk) << f;
  }
}

// ISO 2631-1:1997 Table 3 (principal weightings, factor x 1000 printed to three
// figures), 0.5 to 80 Hz, as transcribed in several public implementations
// (two independent transcriptions agree on every entry used here).
struct Table3Row {
  int n;
  double wk, wd;
};
const std::vector<Table3Row> kIso2631Table3 = {
    {-3, 0.418, 0.853},  {-2, 0.459, 0.944},  {-1, 0.477, 0.992},  {0, 0.482, 1.011},
    {1, 0.484, 1.008},   {2, 0.494, 0.968},   {3, 0.531, 0.890},   {4, 0.631, 0.776},
    {5, 0.804, 0.642},   {6, 0.967, 0.512},   {7, 1.039, 0.409},   {8, 1.054, 0.323},
    {9, 1.036, 0.253},   {10, 0.988, 0.212},  {11, 0.902, 0.161},  {12, 0.768, 0.125},
    {13, 0.636, 0.100},  {14, 0.513, 0.0800}, {15, 0.405, 0.0632}, {16, 0.314, 0.0494},
    {17, 0.246, 0.0388}, {18, 0.186, 0.0295}, {19, 0.132, 0.0211},
};

TEST(WeightingTest, MatchesIso2631Table3AtNominalFrequenciesToOneUnitOfItsLastFigure) {
  // Table 3 was evaluated near the nominal centres (8, 16, 80 Hz rather than
  // 7.943, 15.85, 79.43): at the exact centres, entries on the 1/f slopes
  // differ by up to 1.3 %; at the nominal ones every entry agrees to within one
  // unit of its third printed figure (worst: Wk 1.25 Hz 0.4846 vs 484 and 16 Hz
  // 0.7687 vs 768). The standard does not state the frequencies or rounding it
  // used, so the tolerance is one unit of the last printed figure.
  for (const Table3Row& r : kIso2631Table3) {
    const double f = NominalThirdOctaveCenterHz(Centre(r.n));
    auto half_unit = [](double v) { return std::pow(10.0, std::floor(std::log10(v)) - 2.0); };
    EXPECT_NEAR(WeightingMagnitude(Weighting::kWk, f), r.wk, half_unit(r.wk)) << f;
    if (r.n == 10) continue;  // see the test below
    EXPECT_NEAR(WeightingMagnitude(Weighting::kWd, f), r.wd, half_unit(r.wd)) << f;
  }
}

TEST(WeightingTest, Iso2631Table3WdAt10HzIsAMisprint) {
  // Table 3 prints 212 for Wd at 10 Hz. The standard's own Annex A filter gives
  // 0.2017, ISO 8041-1 Table B.3 prints 0.2017, and the neighbours 0.253 (8 Hz)
  // and 0.161 (12.5 Hz) have geometric mean 0.2018 on Wd's 1/f slope. We follow
  // the filter; this test documents the 5 % discrepancy instead of hiding it.
  const double w = WeightingMagnitude(Weighting::kWd, 10.0);
  EXPECT_NEAR(w, 0.2017, 1e-4);
  EXPECT_NEAR(std::sqrt(0.253 * 0.161), w, 1e-3);
  EXPECT_GT(std::abs(w - 0.212) / 0.212, 0.04);
}

TEST(WeightingTest, LimitsAndShape) {
  for (Weighting w : {Weighting::kWd, Weighting::kWk, Weighting::kWb, Weighting::kWc}) {
    EXPECT_EQ(WeightingMagnitude(w, 0.0), 0.0);
    EXPECT_LT(WeightingMagnitude(w, 1e-3), 1e-4);  // 2nd-order high pass at 0.4 Hz
    EXPECT_LT(WeightingMagnitude(w, 1e4), 1e-4);   // 2nd-order low pass at 100 Hz
  }
  // Wd: flat (within 1.1 %) from 0.8 to 1.6 Hz, then the a-v transition at 2 Hz.
  EXPECT_NEAR(WeightingMagnitude(Weighting::kWd, 1.0), 1.011, 1e-3);
}

TEST(WeightingTest, ComplexResponseHasTheTabulatedMagnitudeAndACausalPhase) {
  for (const Factor& r : kIso8041AnnexB) {
    const double f = Centre(r.n);
    EXPECT_NEAR(std::abs(WeightingResponse(Weighting::kWb, f)), r.wb, kFourFigureTolerance * r.wb);
    EXPECT_NEAR(std::abs(WeightingResponse(Weighting::kWc, f)), r.wc, kFourFigureTolerance * r.wc);
    EXPECT_NEAR(std::abs(WeightingResponse(Weighting::kWd, f)), r.wd, kFourFigureTolerance * r.wd);
    EXPECT_NEAR(std::abs(WeightingResponse(Weighting::kWk, f)), r.wk, kFourFigureTolerance * r.wk);
  }
  // Wd's phase: +180 deg at very low frequency (the 2nd-order high pass), -90 deg
  // far up the a-v transition's 1/f slope below the low pass (1st-order zero at
  // 2 Hz over a 2nd-order pole pair: +90 - 180).
  EXPECT_NEAR(std::abs(std::arg(WeightingResponse(Weighting::kWd, 0.001))), kPi, 0.01);
  EXPECT_NEAR(std::arg(WeightingResponse(Weighting::kWd, 10.0)), -kPi / 2, 0.1);
  EXPECT_EQ(WeightingResponse(Weighting::kWd, 0.0), std::complex<double>(0.0, 0.0));
}

TEST(WeightingTest, WeightedRmsOfANarrowBandIsTheWeightingTimesTheRms) {
  // A 0.2 %-wide band at 6.3 Hz: |W| varies by < 0.1 % across it.
  const double fc = Centre(8);
  Spectrum s{{fc * 0.999, fc, fc * 1.001}, {0.0, 1.0, 0.0}};
  const double rms = Rms(s);
  for (Weighting w : {Weighting::kWd, Weighting::kWk, Weighting::kWb, Weighting::kWc}) {
    EXPECT_NEAR(WeightedRms(s, w), WeightingMagnitude(w, fc) * rms, 1e-3 * rms);
  }
  // The weighted spectrum keeps the grid.
  const Spectrum ws = WeightedSpectrum(s, Weighting::kWd);
  EXPECT_EQ(ws.frequency_hz, s.frequency_hz);
}

// ISO 2631-1974/1978, horizontal fatigue-decreased proficiency boundary, 8 h
// column (m/s^2) at the nominal 1/3-octave centres. The entries are the
// standard's preferred-number roundings of 0.224 max(1, f/2).
const std::vector<std::pair<double, double>> kFdp8h = {
    {1.0, 0.224},  {1.25, 0.224}, {1.6, 0.224}, {2.0, 0.224}, {2.5, 0.280},
    {3.15, 0.355}, {4.0, 0.450},  {5.0, 0.560}, {6.3, 0.710}, {8.0, 0.900},
    {10.0, 1.12},  {12.5, 1.40},  {16.0, 1.80}, {20.0, 2.24}, {25.0, 2.80},
    {31.5, 3.55},  {40.0, 4.50},  {50.0, 5.60}, {63.0, 7.10}, {80.0, 9.00}};

TEST(Iso1974Test, EightHourFdpColumnAtNominalAndExactCentres) {
  // The table is given at the nominal centres; there the shape reproduces the
  // rounded entries within 0.7 % (3.15 Hz: 0.3528 vs 0.355). At the exact centre
  // 10^(n/10), which differs from the nominal by up to 1 % (15.85 vs 16 Hz),
  // within 1.5 %.
  constexpr double kNominalTolerance = 7e-3;
  constexpr double kExactTolerance = 1.5e-2;
  int n = 0;
  for (auto [f_nominal, a_m_s2] : kFdp8h) {
    const double expected = a_m_s2 * kInchesPerMeter;
    EXPECT_NEAR(
        Iso2631_1974HorizontalLimit(f_nominal, 8.0, Iso1974Boundary::kFatigueDecreasedProficiency),
        expected, kNominalTolerance * expected)
        << f_nominal;
    EXPECT_NEAR(
        Iso2631_1974HorizontalLimit(Centre(n), 8.0, Iso1974Boundary::kFatigueDecreasedProficiency),
        expected, kExactTolerance * expected)
        << Centre(n);
    ++n;
  }
}

TEST(Iso1974Test, OneHourColumnAndTheOtherBoundaries) {
  // 1 h FDP plateau 0.85 m/s^2 (1-2 Hz), 1.70 at 4 Hz, 4.25 at 10 Hz, 8.5 at 20 Hz.
  const std::vector<std::pair<double, double>> fdp_1h = {{1.0, 0.85}, {1.6, 0.85},  {2.0, 0.85},
                                                         {4.0, 1.70}, {10.0, 4.25}, {20.0, 8.50}};
  for (auto [f, a] : fdp_1h) {
    EXPECT_NEAR(Iso2631_1974HorizontalLimit(f, 1.0, Iso1974Boundary::kFatigueDecreasedProficiency),
                a * kInchesPerMeter, 1e-9 * a * kInchesPerMeter)
        << f;
  }
  // Reduced comfort = FDP / 3.15, exposure limit = FDP x 2 (the standard's -10 dB
  // and +6 dB). Reduced comfort at 1 h on the plateau: 0.270 m/s^2 = 0.0275 g.
  const double fdp =
      Iso2631_1974HorizontalLimit(1.5, 1.0, Iso1974Boundary::kFatigueDecreasedProficiency);
  EXPECT_NEAR(Iso2631_1974HorizontalLimit(1.5, 1.0, Iso1974Boundary::kReducedComfort), fdp / 3.15,
              1e-12 * fdp);
  EXPECT_NEAR(Iso2631_1974HorizontalLimit(1.5, 1.0, Iso1974Boundary::kExposureLimit), 2.0 * fdp,
              1e-12 * fdp);
  EXPECT_NEAR(Iso2631_1974HorizontalLimit(1.5, 1.0, Iso1974Boundary::kReducedComfort) / 386.08858,
              0.0275, 1e-4);
}

TEST(Iso1974Test, ExposureTimeInterpolationIsMonotonicAndHitsTheTable) {
  const std::vector<std::pair<double, double>> plateau = {
      {1.0 / 60.0, 2.0}, {16.0 / 60.0, 1.5}, {25.0 / 60.0, 1.25}, {1.0, 0.85}, {2.5, 0.5},
      {4.0, 0.355},      {8.0, 0.224},       {16.0, 0.15},        {24.0, 0.1}};
  for (auto [t, a] : plateau) {
    EXPECT_NEAR(Iso2631_1974HorizontalLimit(1.0, t, Iso1974Boundary::kFatigueDecreasedProficiency),
                a * kInchesPerMeter, 1e-9 * a * kInchesPerMeter)
        << t;
  }
  double previous = 1e300;
  for (double t = 1.0 / 60.0; t <= 24.0; t *= 1.05) {
    const double a = Iso2631_1974HorizontalLimit(1.0, t, Iso1974Boundary::kReducedComfort);
    EXPECT_LT(a, previous) << t;
    previous = a;
  }
  // Log-log: halfway (geometric) between 8 h and 16 h lies sqrt(0.224 * 0.15).
  EXPECT_NEAR(Iso2631_1974HorizontalLimit(1.0, std::sqrt(8.0 * 16.0),
                                          Iso1974Boundary::kFatigueDecreasedProficiency),
              std::sqrt(0.224 * 0.15) * kInchesPerMeter, 1e-9);
}

TEST(Iso1974Test, MaxBandRatioFindsTheWorstBandInsideTheRange) {
  const auto rc = Iso1974Boundary::kReducedComfort;
  std::vector<BandRms> bands;
  for (int n = -5; n <= 10; ++n) {  // 0.32 ... 10 Hz
    const double fc = Centre(n);
    bands.push_back(BandRms{fc, fc / std::pow(10.0, 0.05), fc * std::pow(10.0, 0.05), 1.0});
  }
  bands[2].rms = 1e6;  // 0.63 Hz: outside the standard, ignored
  // With equal band rms the worst band is on the 1-2 Hz plateau.
  const double plateau = Iso2631_1974HorizontalLimit(1.0, 2.5, rc);
  EXPECT_NEAR(Iso2631_1974MaxBandRatio(bands, 2.5, rc), 1.0 / plateau, 1e-12);
  bands.back().rms = 10.0;  // 10 Hz band, limit 5x the plateau: ratio 2 / plateau
  EXPECT_NEAR(Iso2631_1974MaxBandRatio(bands, 2.5, rc), 2.0 / plateau, 1e-12);
  EXPECT_EQ(Iso2631_1974MaxBandRatio({}, 2.5, rc), 0.0);
}

TEST(Iso1974Test, UndefinedOutsideTheStandardsRange) {
  const auto fdp = Iso1974Boundary::kFatigueDecreasedProficiency;
  EXPECT_TRUE(std::isnan(Iso2631_1974HorizontalLimit(0.8, 1.0, fdp)));
  EXPECT_TRUE(std::isnan(Iso2631_1974HorizontalLimit(100.0, 1.0, fdp)));
  EXPECT_TRUE(std::isnan(Iso2631_1974HorizontalLimit(1.0, 25.0, fdp)));
  EXPECT_TRUE(std::isnan(Iso2631_1974HorizontalLimit(1.0, 0.5 / 60.0, fdp)));
  EXPECT_TRUE(std::isnan(Iso2631_1974HorizontalLimit(std::nan(""), 1.0, fdp)));
  EXPECT_FALSE(std::isnan(Iso2631_1974HorizontalLimit(Centre(19), 24.0, fdp)));
}

}  // namespace
}  // namespace railopt::ride
