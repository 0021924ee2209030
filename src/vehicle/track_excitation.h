// Synthesized track irregularities for the time-domain car. One Gaussian
// realization each of alignment and cross-level (signal::SynthesisCoefficients,
// independent seeds drawn from `seed`) from the temporal PSDs a TrackInput
// gives at the car's speed, periodic over the record. Every wheelset sees the
// same track delayed by tau_j (LateralMatrices::delay_s). What the car needs of
// it is formed exactly in the frequency domain (a delay is exp(-j w tau_j), a
// derivative j w) and then sampled:
//   - the generalized track force q = BK u + BC u' + BM u'' (eq 3.4.2) on the
//     DOFs it reaches (lbf, lbf-in);
//   - the track part of each truck's secondary stroke, stroke_u[k] u (in), and
//     its rate (in/s).
// Internal units; time s.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <railopt/signal/fft.h>
#include <railopt/track/track_psd.h>
#include <railopt/vehicle/lateral_model.h>

namespace railopt::vehicle {

struct TrackExcitationOptions {
  double duration_s = 60.0;  // record length T (the realization's period), > 0
  double interval_s = 5e-4;  // sample interval, > 0; T / interval samples (rounded)
  double f_max_hz = 200.0;   // the PSDs are zero above this (the frequency model's grid end), > 0
  std::uint64_t seed = 1;    // alignment and cross-level realizations follow from it
  // Every signal is faded in over [0, ramp_s] by (1 - cos(pi t / ramp_s)) / 2,
  // so that a car starting at rest meets the track gently (the record's start
  // is a random point of the track, inches off the car's rest position); 0:
  // no fade. The time-domain car fades over its warm-up.
  double ramp_s = 0.0;
  bool IsValid(std::string* error) const;
};

class TrackExcitation {
 public:
  // Throws UserError when the options are invalid.
  TrackExcitation(const LateralMatrices& m, const track::TrackInput& track,
                  const TrackExcitationOptions& options);

  long samples() const { return samples_; }
  std::uint64_t seed() const { return seed_; }
  double interval_s() const { return interval_s_; }
  // The DOFs with a nonzero generalized track force (Dof indices).
  const std::vector<int>& force_dofs() const { return force_dofs_; }
  // Sample i (periodic: any i >= 0 is taken modulo samples()) of the track
  // force on force_dofs()[j], of stroke_u[k] u and of its rate.
  double Force(size_t j, long i) const { return ForceAt(j, Wrapped(i)); }
  double Stroke(int k, long i) const { return StrokeAt(k, Wrapped(i)); }
  double StrokeRate(int k, long i) const { return StrokeRateAt(k, Wrapped(i)); }
  // The alignment and cross-level the first wheelset sees at sample i (in).
  double Alignment(long i) const { return Signal(kAlignment)[Wrapped(i)]; }
  double Crosslevel(long i) const { return Signal(kCrosslevel)[Wrapped(i)]; }
  // The same by a wrapped index (Wrapped(i)): one division for a stage's
  // several signals.
  size_t Wrapped(long i) const { return static_cast<size_t>(i % samples_); }
  double ForceAt(size_t j, size_t index) const { return Signal(kFirstForce + j)[index]; }
  double StrokeAt(int k, size_t index) const {
    return Signal(kStroke + static_cast<size_t>(k))[index];
  }
  double StrokeRateAt(int k, size_t index) const {
    return Signal(kStrokeRate + static_cast<size_t>(k))[index];
  }

 private:
  // The signals' places in the one buffer that holds them.
  enum : size_t {
    kAlignment = 0,
    kCrosslevel,
    kStroke,
    kStrokeRate = kStroke + 2,
    kFirstForce = kStrokeRate + 2
  };
  const double* Signal(size_t s) const { return signals_.data() + s * stride_; }
  double* Signal(size_t s) { return signals_.data() + s * stride_; }
  std::span<double> SignalSpan(size_t s) { return {Signal(s), static_cast<size_t>(samples_)}; }
  void FadeIn(double ramp_s, double interval_s);
  long samples_ = 0;
  std::uint64_t seed_ = 0;
  double interval_s_ = 0.0;
  std::vector<int> force_dofs_;
  // Every signal, one after the other at `stride_` (samples_ rounded up to
  // the FFT's alignment), written by the transforms in place.
  size_t stride_ = 0;
  signal::FftBuffer<double> signals_;
};

}  // namespace railopt::vehicle
