// The Welch PSD against a peer: scipy.signal.welch (scipy 1.10.1) on the same
// samples and settings (Hann, 256-sample segments, 128 overlap, one-sided
// density), values computed by tests/signal/peer/welch_scipy.py and stored here.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <railopt/signal/welch.h>

namespace railopt::signal {
namespace {

// The peer script's signal: two tones, a deterministic sawtooth-like
// integer sequence and a slow ramp (integer arithmetic, so both sides build
// the same samples).
std::vector<double> PeerSignal() {
  constexpr double pi = 3.14159265358979323846;  // the peer script's literal
  constexpr double fs = 200.0;
  constexpr int n = 2000;
  std::vector<double> x(n);
  for (int t = 0; t < n; ++t) {
    x[static_cast<size_t>(t)] =
        std::sin(2 * pi * 3.1 * t / fs) + 0.5 * std::cos(2 * pi * 17.3 * t / fs + 0.3) +
        0.1 * static_cast<double>((static_cast<long>(t) * 7919) % 101) / 101.0 + 0.02 * t / n;
  }
  return x;
}

struct PeerBin {
  int k;
  double psd;
};

void ExpectMatchesPeer(Detrend detrend, const std::vector<PeerBin>& peer) {
  WelchOptions options;
  options.resolution_hz = 200.0 / 256.0;
  options.overlap = 0.5;
  options.detrend = detrend;
  const std::vector<double> x = PeerSignal();
  const WelchEstimator estimator(200.0, x.size(), options, "peer");
  ASSERT_EQ(estimator.plan().segments, 14);  // scipy: (2000 - 256) / 128 + 1
  const PsdEstimate estimate = estimator.Estimate(x);
  ASSERT_EQ(estimate.psd.size(), 129u);
  for (const PeerBin& bin : peer) {
    EXPECT_NEAR(estimate.psd[static_cast<size_t>(bin.k)], bin.psd, 1e-9 * bin.psd)
        << "bin " << bin.k;
  }
}

TEST(WelchPeerTest, MeanDetrendEqualsScipyWelchTo1e9) {
  ExpectMatchesPeer(Detrend::kMean, {{0, 3.7108226460271852e-05},
                                     {1, 1.1444167760542204e-05},
                                     {2, 1.4398920759227931e-05},
                                     {3, 0.11715881755695778},
                                     {4, 0.42610202356116378},
                                     {5, 0.096683640477450677},
                                     {8, 1.4143383902031965e-05},
                                     {16, 1.9699256478808841e-06},
                                     {22, 0.10385939252093759},
                                     {40, 5.9828919956382933e-06},
                                     {64, 4.0551441210851588e-06},
                                     {89, 4.9230500100156964e-06},
                                     {100, 1.0762571069711424e-07},
                                     {127, 1.6713296835000194e-06},
                                     {128, 1.8153342622582512e-07}});
}

TEST(WelchPeerTest, LinearDetrendEqualsScipyWelchTo1e9) {
  ExpectMatchesPeer(Detrend::kLinear, {{0, 3.2871074054675435e-05},
                                       {1, 0.0026192170869842775},
                                       {2, 0.00020499964325951733},
                                       {3, 0.11576128889862905},
                                       {4, 0.42717535680659002},
                                       {5, 0.096428583299227974},
                                       {8, 1.4139775838543593e-05},
                                       {16, 1.9723499606138525e-06},
                                       {22, 0.10385891410886695},
                                       {40, 5.9826592102720013e-06},
                                       {64, 4.0551795769438177e-06},
                                       {89, 4.923065447040672e-06},
                                       {100, 1.0762489139676056e-07},
                                       {127, 1.6713294705524143e-06},
                                       {128, 1.8153342622582745e-07}});
}

}  // namespace
}  // namespace railopt::signal
