// The ISO 2631-1 / EN 12299 frequency weightings applied to a sampled record in
// the time domain: the weighted acceleration a_w(t) whose 5 s rms values EN 12299
// takes the 95th percentile of.
//
// The standards define each weighting as an analogue filter (ISO 2631-1:1997
// Annex A, eqs A.1-A.4; ride::WeightingResponse). A bilinear-transform IIR of it
// at the 200 Hz of a ride test is 0.8 % low at 10 Hz and 19 % low at 50 Hz (its
// 1/f slope folds onto Nyquist), so the filter is instead applied exactly: the
// record (mean removed, then zero-padded so that the filter's response to the end
// of the record dies out before it would wrap round) is transformed, multiplied
// bin by bin by the complex analogue response H(j 2 pi f_k), and transformed back.
// For a band-limited record this is the output of the analogue filter started at
// rest at the first sample, causal phase included; the start-up transient of the
// real filter is kept (it is what an instrument would show). docs/signal.md
// "Weighted acceleration".
#pragma once

#include <span>
#include <vector>

#include <railopt/ride/iso2631.h>

namespace railopt::signal {

// Zero padding after the record, s: the slowest pole of every weighting is the
// 0.4 Hz Butterworth high pass (decay 2 pi 0.4 / sqrt 2 = 1.78 /s), whose impulse
// response falls by e^-44 in 25 s.
inline constexpr double kWeightingSettleS = 25.0;

// a_w(t_i) for the samples x (any unit; the result is in the same unit) taken at
// sample_rate_hz (> 0, checked). The record's mean is removed first (every
// weighting blocks dc). An empty record gives an empty result.
std::vector<double> WeightedRecord(std::span<const double> x, double sample_rate_hz,
                                   ride::Weighting weighting);

}  // namespace railopt::signal
