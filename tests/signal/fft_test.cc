#include <railopt/signal/fft.h>

#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace railopt::signal {
namespace {

TEST(RealFftTest, ForwardMatchesTheDefinitionAndInverseUndoesIt) {
  for (int n : {8, 9, 1000}) {
    std::vector<double> x(static_cast<size_t>(n));
    for (int t = 0; t < n; ++t) x[static_cast<size_t>(t)] = std::sin(0.3 * t) + 0.01 * t * t;
    const auto fft = RealFft::Get(n);
    EXPECT_EQ(fft, RealFft::Get(n));  // planned once, reused
    const std::vector<std::complex<double>> spectrum = fft->Forward(x);
    ASSERT_EQ(spectrum.size(), static_cast<size_t>(n / 2 + 1));
    for (int k : {0, 1, n / 2}) {
      std::complex<double> direct = 0.0;
      for (int t = 0; t < n; ++t) {
        direct += x[static_cast<size_t>(t)] * std::polar(1.0, -2.0 * std::numbers::pi * k * t / n);
      }
      EXPECT_NEAR(std::abs(spectrum[static_cast<size_t>(k)] - direct), 0.0, 1e-9 * n) << n;
    }
    const std::vector<double> back = fft->Inverse(spectrum);
    for (int t = 0; t < n; ++t) {
      EXPECT_NEAR(back[static_cast<size_t>(t)] / n, x[static_cast<size_t>(t)], 1e-9);
    }
  }
}

TEST(RealFftTest, ConcurrentUseGivesIdenticalResults) {
  const int n = 4096;
  std::vector<double> x(n);
  for (int t = 0; t < n; ++t) x[static_cast<size_t>(t)] = std::cos(0.01 * t * t);
  const std::vector<std::complex<double>> reference = RealFft::Get(n)->Forward(x);
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&, i] {
      for (int repeat = 0; repeat < 50; ++repeat) {
        // Get() from several threads at once, and new lengths planned concurrently.
        RealFft::Get(100 + i * 7 + repeat);
        if (RealFft::Get(n)->Forward(x) != reference) ++mismatches[static_cast<size_t>(i)];
      }
    });
  }
  for (auto& thread : threads) thread.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

}  // namespace
}  // namespace railopt::signal
