#include <railopt/signal/fft.h>

#include <fftw3.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <utility>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <railopt/core/error.h>

namespace railopt::signal {
namespace {

// FFTW's planner (and fftw_destroy_plan) must not run concurrently.
std::mutex& PlannerMutex() {
  static std::mutex mutex;
  return mutex;
}

struct RealDeleter {
  void operator()(double* p) const { fftw_free(p); }
};
struct ComplexDeleter {
  void operator()(fftw_complex* p) const { fftw_free(p); }
};
using RealBuffer = std::unique_ptr<double, RealDeleter>;
using ComplexBuffer = std::unique_ptr<fftw_complex, ComplexDeleter>;

// fftw_alloc_* gives the SIMD alignment the plans were made for, so the new-array
// execute functions are valid on these buffers.
RealBuffer AllocReal(int n) { return RealBuffer(fftw_alloc_real(static_cast<size_t>(n))); }
ComplexBuffer AllocComplex(int n) {
  return ComplexBuffer(fftw_alloc_complex(static_cast<size_t>(n)));
}

// Buffers from 2 MB up start on a huge page boundary and ask for huge pages.
constexpr size_t kHugePage = size_t{2} << 20;

}  // namespace

template <class T>
FftBuffer<T>::FftBuffer(size_t size) : size_(size) {
  if (size == 0) return;
  const size_t bytes = size * sizeof(T);
  if (bytes >= kHugePage) {
    const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    data_ = static_cast<T*>(std::aligned_alloc(kHugePage, rounded));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    // Advice only: without huge pages the buffer works the same, slower to touch.
    if (data_) madvise(data_, rounded, MADV_HUGEPAGE);
#endif
  } else {
    data_ = static_cast<T*>(fftw_malloc(bytes));
  }
  RAILOPT_CHECK(data_ != nullptr, "FFT buffer allocation failed");
  std::memset(static_cast<void*>(data_), 0, bytes);
}

template <class T>
FftBuffer<T>& FftBuffer<T>::operator=(FftBuffer&& other) noexcept {
  if (this != &other) {
    FftBuffer gone(std::move(*this));
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
  }
  return *this;
}

template <class T>
FftBuffer<T>::~FftBuffer() {
  if (!data_) return;
  if (size_ * sizeof(T) >= kHugePage) {
    std::free(data_);
  } else {
    fftw_free(data_);
  }
}

template class FftBuffer<double>;
template class FftBuffer<std::complex<double>>;

struct RealFft::Plans {
  fftw_plan forward = nullptr;
  fftw_plan inverse = nullptr;
};

RealFft::RealFft(int n) : n_(n), plans_(std::make_unique<Plans>()) {
  RealBuffer real = AllocReal(n);
  ComplexBuffer complex = AllocComplex(n / 2 + 1);
  RAILOPT_CHECK(real && complex, "FFTW allocation failed");
  // Caller holds PlannerMutex().
  plans_->forward = fftw_plan_dft_r2c_1d(n, real.get(), complex.get(), FFTW_ESTIMATE);
  plans_->inverse =
      fftw_plan_dft_c2r_1d(n, complex.get(), real.get(), FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
  RAILOPT_CHECK(plans_->forward != nullptr && plans_->inverse != nullptr, "FFTW planning failed");
}

RealFft::~RealFft() {
  std::lock_guard<std::mutex> lock(PlannerMutex());
  fftw_destroy_plan(plans_->forward);
  fftw_destroy_plan(plans_->inverse);
}

std::shared_ptr<const RealFft> RealFft::Get(int n) {
  RAILOPT_CHECK(n >= 2, "FFT length must be >= 2");
  // Plans live as long as the process: a study uses a handful of segment lengths.
  static std::map<int, std::shared_ptr<const RealFft>>* cache =
      new std::map<int, std::shared_ptr<const RealFft>>();
  std::lock_guard<std::mutex> lock(PlannerMutex());
  auto it = cache->find(n);
  if (it != cache->end()) return it->second;
  std::shared_ptr<const RealFft> fft(new RealFft(n));
  cache->emplace(n, fft);
  return fft;
}

std::vector<std::complex<double>> RealFft::Forward(std::span<const double> x) const {
  RAILOPT_CHECK(x.size() == static_cast<size_t>(n_), "FFT input length");
  RealBuffer in = AllocReal(n_);
  ComplexBuffer out = AllocComplex(n_ / 2 + 1);
  std::copy(x.begin(), x.end(), in.get());
  fftw_execute_dft_r2c(plans_->forward, in.get(), out.get());
  std::vector<std::complex<double>> result(static_cast<size_t>(n_ / 2 + 1));
  for (size_t k = 0; k < result.size(); ++k) result[k] = {out.get()[k][0], out.get()[k][1]};
  return result;
}

std::vector<double> RealFft::Inverse(std::span<const std::complex<double>> spectrum) const {
  RAILOPT_CHECK(spectrum.size() == static_cast<size_t>(n_ / 2 + 1), "inverse FFT input length");
  ComplexBuffer in = AllocComplex(n_ / 2 + 1);
  RealBuffer out = AllocReal(n_);
  for (size_t k = 0; k < spectrum.size(); ++k) {
    in.get()[k][0] = spectrum[k].real();
    in.get()[k][1] = spectrum[k].imag();
  }
  in.get()[0][1] = 0.0;  // a real signal's DC (and even-n Nyquist) term is real
  if (n_ % 2 == 0) in.get()[n_ / 2][1] = 0.0;
  fftw_execute_dft_c2r(plans_->inverse, in.get(), out.get());
  return std::vector<double>(out.get(), out.get() + n_);
}

void RealFft::InverseInto(std::span<std::complex<double>> spectrum, std::span<double> out) const {
  RAILOPT_CHECK(
      spectrum.size() == static_cast<size_t>(n_ / 2 + 1) && out.size() == static_cast<size_t>(n_),
      "inverse FFT lengths");
  // std::complex<double> has fftw_complex's layout (FFTW manual 4.1.1).
  auto* in = reinterpret_cast<fftw_complex*>(spectrum.data());
  if (fftw_alignment_of(reinterpret_cast<double*>(in)) != 0 || fftw_alignment_of(out.data()) != 0) {
    const std::vector<double> x = Inverse(spectrum);
    std::copy(x.begin(), x.end(), out.begin());
    return;
  }
  in[0][1] = 0.0;  // as Inverse: a real signal's DC (and even-n Nyquist) term is real
  if (n_ % 2 == 0) in[n_ / 2][1] = 0.0;
  fftw_execute_dft_c2r(plans_->inverse, in, out.data());
}

}  // namespace railopt::signal
