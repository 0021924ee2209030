// Running statistics as AIRMASS.FOR accumulates them (appendix E): one sample per
// time step, mean = sum/N and variance = (sum x^2 - (sum x)^2/N)/(N-1). The
// thesis' "RMS" values are the square roots of these variances (the standard
// deviation about the mean); the mean is reported separately.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace railopt::pneumatic {

class RunningStats {
 public:
  void Add(double x) {
    // Shifted sums (shift = first sample) keep the FORTRAN's sum/sum-of-squares
    // formula free of cancellation in double precision, without a division per
    // sample (this runs once per step on the hot path).
    if (n_ == 0) shift_ = x;
    ++n_;
    const double d = x - shift_;
    sum_ += d;
    sum2_ += d * d;
    const double a = std::abs(x);
    peak_ = a > peak_ ? a : peak_;
  }
  long count() const { return n_; }
  double Mean() const { return n_ > 0 ? shift_ + sum_ / static_cast<double>(n_) : 0.0; }
  // sqrt of the (N-1) variance: the thesis' "RMS".
  double Rms() const {
    if (n_ < 2) return 0.0;
    const double n = static_cast<double>(n_);
    const double variance = (sum2_ - sum_ * sum_ / n) / (n - 1.0);
    return std::sqrt(NonNegative(variance));
  }
  // Root of the mean square about zero (differs from Rms() when the mean is not 0).
  double RootMeanSquare() const {
    if (n_ == 0) return 0.0;
    const double n = static_cast<double>(n_);
    const double mean = Mean();
    const double m2 = sum2_ - sum_ * sum_ / n;
    return std::sqrt(mean * mean + NonNegative(m2) / n);
  }
  double PeakAbs() const { return peak_; }

  // The statistics of accumulated parts (RunningStatsBlock's columns).
  static RunningStats FromParts(long n, double shift, double sum, double sum2, double peak) {
    RunningStats s;
    s.n_ = n;
    s.shift_ = shift;
    s.sum_ = sum;
    s.sum2_ = sum2;
    s.peak_ = peak;
    return s;
  }

 private:
  // A rounding residue below 0 is 0. NaN stays NaN: sums that overflowed
  // (inf - inf) are not a zero variance, and the model's finiteness check must
  // see them.
  static double NonNegative(double v) { return v > 0.0 ? v : (std::isnan(v) ? v : 0.0); }

  long n_ = 0;
  double shift_ = 0.0;
  double sum_ = 0.0;
  double sum2_ = 0.0;
  double peak_ = 0.0;
};

// Largest |x| of the samples given.
class PeakTracker {
 public:
  void Add(double x) {
    const double a = std::abs(x);
    peak_ = a > peak_ ? a : peak_;
  }
  double PeakAbs() const { return peak_; }
  static PeakTracker FromPeak(double peak) {
    PeakTracker p;
    p.peak_ = peak;
    return p;
  }

 private:
  double peak_ = 0.0;
};

// N running statistics fed together, one sample of each per Add: one count and
// column arrays, so the per-step update of a simulation's statistics is one
// vectorizable loop instead of N separate objects (the once-per-step
// statistics were 15 % of a pneumatic run). Column j equals a RunningStats fed
// the same samples, bit for bit.
template <std::size_t N>
class RunningStatsBlock {
 public:
  void Add(const std::array<double, N>& x) {
    if (n_ == 0) shift_ = x;
    ++n_;
    for (std::size_t j = 0; j < N; ++j) {
      const double d = x[j] - shift_[j];
      sum_[j] += d;
      sum2_[j] += d * d;
      const double a = std::abs(x[j]);
      peak_[j] = a > peak_[j] ? a : peak_[j];
    }
  }
  long count() const { return n_; }
  RunningStats Column(std::size_t j) const {
    return RunningStats::FromParts(n_, shift_[j], sum_[j], sum2_[j], peak_[j]);
  }

 private:
  long n_ = 0;
  std::array<double, N> shift_{}, sum_{}, sum2_{}, peak_{};
};

// N peak trackers fed together (see RunningStatsBlock).
template <std::size_t N>
class PeakBlock {
 public:
  void Add(const std::array<double, N>& x) {
    for (std::size_t j = 0; j < N; ++j) {
      const double a = std::abs(x[j]);
      peak_[j] = a > peak_[j] ? a : peak_[j];
    }
  }
  double PeakAbs(std::size_t j) const { return peak_[j]; }

 private:
  std::array<double, N> peak_{};
};

}  // namespace railopt::pneumatic
