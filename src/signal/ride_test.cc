#include <railopt/signal/ride_test.h>

#include <cmath>
#include <limits>
#include <memory>

#include <railopt/core/error.h>
#include <railopt/core/format.h>
#include <railopt/core/units.h>
#include <railopt/ride/en12299.h>
#include <railopt/ride/sperling.h>
#include <railopt/signal/weighting_filter.h>

namespace railopt::signal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Fewest samples per segment: bins 2 .. N/2 - 1 (the reliable ones below Nyquist,
// PsdEstimate::first_reliable_bin) must be at least two.
constexpr int kMinSegmentLength = 8;

// A record-length problem, at the record's last line and its time column.
[[noreturn]] void ThrowTooShort(const TimeHistory& history, const std::string& message) {
  const int line = history.lines.empty() ? history.header_line : history.lines.back();
  throw CsvError(history.source, line, 1, "time", message);
}

ComfortIndices IndicesOf(const Channel& channel, const PsdEstimate& psd, double sample_rate_hz,
                         const RideTestOptions& options) {
  const double to_internal = channel.column.parsed.factor;  // -> in/s^2
  const double to_m_s2 = units::FromInternal(to_internal, "m/s^2");
  ComfortIndices out{kNaN, kNaN, kNaN, {}};
  if (options.iso2631 || options.en12299) {
    std::vector<double> weighted =
        WeightedRecord(channel.values, sample_rate_hz, ride::Weighting::kWd);
    double sum = 0.0;
    for (double& v : weighted) {
      v *= to_m_s2;
      sum += v * v;
    }
    if (options.iso2631) out.wd_rms_m_s2 = std::sqrt(sum / static_cast<double>(weighted.size()));
    if (options.en12299) {
      out.window_rms_m_s2 = ride::WindowRms(weighted, sample_rate_hz, options.nmv_window_s);
      out.nmv = 6.0 * ride::Percentile(out.window_rms_m_s2, options.nmv_percentile);
    }
  }
  if (options.sperling) {
    ride::Spectrum spectrum = psd.ToSpectrum();
    for (double& v : spectrum.psd) v *= to_internal * to_internal;
    out.sperling_wz = ride::SperlingWz(spectrum, ride::SperlingDirection::kLateral);
  }
  return out;
}

}  // namespace

bool RideTestOptions::IsValid(std::string* error) const {
  if (!welch.IsValid(error) || !rms.IsValid(error)) return false;
  if (!(confidence_level > 0.0 && confidence_level < 1.0)) {
    if (error) *error = "confidence_level must be in (0, 1)";
    return false;
  }
  if (!(nmv_window_s > 0.0) || !(nmv_percentile > 0.0 && nmv_percentile < 1.0)) {
    if (error) *error = "N_MV window must be > 0 s and its percentile in (0, 1)";
    return false;
  }
  return true;
}

bool IsAcceleration(const ColumnName& column) {
  static const units::Dimension kAcceleration = units::Parse("m/s^2", nullptr)->dimension;
  return column.parsed.dimension == kAcceleration;
}

RideTestAnalysis AnalyzeRideTest(const TimeHistory& history, const RideTestOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw UserError(SourceLocation{history.source, 0}, "", error);
  std::unique_ptr<WelchEstimator> estimator;
  try {
    estimator = std::make_unique<WelchEstimator>(history.sample_rate_hz, history.size(),
                                                 options.welch, history.source);
  } catch (const UserError& e) {
    ThrowTooShort(history, e.message());
  }
  RideTestAnalysis out;
  out.plan = estimator->plan();
  if (out.plan.segment_length < kMinSegmentLength) {
    ThrowTooShort(history, "resolution " + FormatNumber(out.plan.resolution_hz) +
                               " Hz gives segments of " + std::to_string(out.plan.segment_length) +
                               " samples; a PSD of reliable bins needs at least " +
                               std::to_string(kMinSegmentLength));
  }
  bool any_acceleration = false;
  for (const Channel& c : history.channels) any_acceleration |= IsAcceleration(c.column);
  const double blocks = history.duration_s() / options.nmv_window_s;
  if (options.en12299 && any_acceleration && blocks < 1.0) {
    ThrowTooShort(history, "EN 12299 N_MV needs at least one " +
                               FormatNumber(options.nmv_window_s) + " s block; the record has " +
                               FormatNumber(history.duration_s()) + " s");
  }
  for (const Channel& channel : history.channels) {
    RideTestChannel c;
    c.column = channel.column;
    c.psd = estimator->Estimate(channel.values);
    c.psd.name = channel.column.name;
    c.psd.unit = channel.column.unit;
    c.band = ChiSquareBand(c.psd, options.confidence_level);
    c.rms = SummarizeRms(c.psd, options.rms);
    if (IsAcceleration(channel.column)) {
      c.indices = IndicesOf(channel, c.psd, history.sample_rate_hz, options);
    }
    out.channels.push_back(std::move(c));
  }
  return out;
}

}  // namespace railopt::signal
