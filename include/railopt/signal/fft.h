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
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace railopt::signal {

// A zero-initialized array of `size` values aligned for the FFTs' new-array
// execution (RealFft::InverseInto). A large one asks for transparent huge
// pages: a fresh buffer's first touch costs one page fault per 4 kB page
// otherwise, which on a virtual machine costs more than the transform itself.
template <class T>
class FftBuffer {
 public:
  FftBuffer() = default;
  explicit FftBuffer(size_t size);
  FftBuffer(FftBuffer&& other) noexcept : data_(other.data_), size_(other.size_) {
    other.data_ = nullptr;
    other.size_ = 0;
  }
  FftBuffer& operator=(FftBuffer&& other) noexcept;
  FftBuffer(const FftBuffer&) = delete;
  FftBuffer& operator=(const FftBuffer&) = delete;
  ~FftBuffer();

  T* data() { return data_; }
  const T* data() const { return data_; }
  size_t size() const { return size_; }
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }
  std::span<T> span() { return {data_, size_}; }
  std::span<const T> span() const { return {data_, size_}; }

 private:
  T* data_ = nullptr;
  size_t size_ = 0;
};
extern template class FftBuffer<double>;
extern template class FftBuffer<std::complex<double>>;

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
  // The same transform without copies: from `spectrum` (n/2 + 1 values, which
  // it overwrites) into `out` (n values). Bit-identical to Inverse. Both
  // should start on an FftBuffer's alignment; else they are copied first.
  void InverseInto(std::span<std::complex<double>> spectrum, std::span<double> out) const;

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
