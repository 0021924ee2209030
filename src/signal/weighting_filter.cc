#include <railopt/signal/weighting_filter.h>

#include <cmath>
#include <complex>
#include <numeric>

#include <railopt/core/error.h>
#include <railopt/signal/fft.h>

namespace railopt::signal {
namespace {

// The smallest n' >= n of the form 2^a 3^b 5^c: FFTW is fastest on such lengths.
int SmoothLength(size_t n) {
  for (size_t m = std::max<size_t>(n, 2);; ++m) {
    size_t r = m;
    for (size_t p : {2, 3, 5}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return static_cast<int>(m);
  }
}

}  // namespace

std::vector<double> WeightedRecord(std::span<const double> x, double sample_rate_hz,
                                   ride::Weighting weighting) {
  RAILOPT_CHECK(sample_rate_hz > 0.0 && std::isfinite(sample_rate_hz),
                "WeightedRecord: sample_rate_hz must be > 0");
  if (x.empty()) return {};
  const size_t pad = static_cast<size_t>(std::ceil(kWeightingSettleS * sample_rate_hz));
  const int n = SmoothLength(x.size() + pad);
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  std::vector<double> padded(static_cast<size_t>(n), 0.0);
  for (size_t i = 0; i < x.size(); ++i) padded[i] = x[i] - mean;
  const std::shared_ptr<const RealFft> fft = RealFft::Get(n);
  std::vector<std::complex<double>> spectrum = fft->Forward(padded);
  const double df = sample_rate_hz / n;
  for (size_t k = 0; k < spectrum.size(); ++k) {
    // 1/n: Inverse is unnormalized.
    spectrum[k] *= ride::WeightingResponse(weighting, static_cast<double>(k) * df) / double(n);
  }
  std::vector<double> y = fft->Inverse(spectrum);
  y.resize(x.size());
  return y;
}

}  // namespace railopt::signal
