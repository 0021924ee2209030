// Real FFTs of one length through FFTW3, planned once per length and reused.
//
// Thread safety: FFTW's planner is not thread-safe, its execute functions are.
// RealFft::Get() plans under a process-wide mutex and caches the plan for the life
// of the process, so concurrent Get() calls are safe; Forward() and Inverse() only
// call fftw_execute_dft_r2c / _c2r on buffers local to the call ("new-array
// execute", FFTW manual 4.6), so one RealFft may be used by many threads at once.
// Plans use FFTW_ESTIMATE: deterministic (the same plan, hence bit-identical
// results, on every run) and it does not touch the arrays while planning.
#pragma once

#include <complex>
#include <memory>
#include <span>
#include <vector>

namespace railopt::signal {

class RealFft {
 public:
  // The transforms of length n (>= 2), planned on first use. Never null.
  static std::shared_ptr<const RealFft> Get(int n);

  int size() const { return n_; }

  // X[k] = sum_t x[t] exp(-2 pi i k t / n), k = 0..n/2 (unnormalized). x.size() == n.
  std::vector<std::complex<double>> Forward(std::span<const double> x) const;

  // x[t] = sum_{k=0}^{n-1} X[k] exp(+2 pi i k t / n) for the Hermitian X whose first
  // n/2 + 1 values are given (unnormalized: Inverse(Forward(x)) = n x). The
  // imaginary parts of X[0] (and of X[n/2] for even n) are ignored.
  std::vector<double> Inverse(std::span<const std::complex<double>> spectrum) const;

  ~RealFft();
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

 private:
  explicit RealFft(int n);
  struct Plans;
  int n_;
  std::unique_ptr<Plans> plans_;
};

}  // namespace railopt::signal
