// A ride test processed: per channel of a time history, the Welch PSD with its
// chi-square band, the rms and the 1/3-octave band rms; per acceleration channel
// the comfort indices. The computation behind the `ride-test` study kind
// (docs/signal.md "Ride tests", docs/ride-indices.md).
//
// Indices (every acceleration channel is taken as a horizontal, lateral one):
//  - ISO 2631-1 Wd-weighted rms of the whole record, m/s^2: the rms of the
//    time-domain weighted record (signal/weighting_filter.h);
//  - EN 12299 N_MV for one axis, simplified method: 6 a_P95, a_P95 the 95th
//    percentile of the rms of consecutive, non-overlapping 5 s blocks of that
//    weighted record (an incomplete last block dropped), the percentile by linear
//    interpolation between order statistics (Hyndman & Fan type 7:
//    ride::Percentile);
//  - Sperling W_z, lateral, from the Welch PSD (ride::SperlingWz).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <railopt/signal/csv.h>
#include <railopt/signal/time_history.h>
#include <railopt/signal/welch.h>

namespace railopt::signal {

struct RideTestOptions {
  WelchOptions welch;
  RmsOptions rms;  // the total rms band and the 1/3-octave centres
  double confidence_level = 0.95;
  bool iso2631 = true;   // Wd-weighted rms
  bool en12299 = true;   // N_MV
  bool sperling = true;  // W_z
  double nmv_window_s = 5.0;
  double nmv_percentile = 0.95;
  bool IsValid(std::string* error) const;
};

struct ComfortIndices {
  double wd_rms_m_s2 = 0.0;             // NaN when not asked for
  double nmv = 0.0;                     // NaN when not asked for
  double sperling_wz = 0.0;             // NaN when not asked for
  std::vector<double> window_rms_m_s2;  // the 5 s Wd rms values behind nmv
};

struct RideTestChannel {
  ColumnName column;
  PsdEstimate psd;  // column.unit^2/Hz
  ConfidenceBand band;
  RmsSummary rms;                         // column.unit
  std::optional<ComfortIndices> indices;  // acceleration channels only
};

struct RideTestAnalysis {
  WelchPlan plan;
  std::vector<RideTestChannel> channels;
};

// Whether a column's unit is an acceleration (g, m/s^2, in/s^2, ...).
bool IsAcceleration(const ColumnName& column);

// Every channel of `history`. Throws CsvError naming the file, its last data line
// and the time column when the record is too short for the Welch options (or,
// with en12299, for one N_MV block); UserError for invalid options.
RideTestAnalysis AnalyzeRideTest(const TimeHistory& history, const RideTestOptions& options);

}  // namespace railopt::signal
