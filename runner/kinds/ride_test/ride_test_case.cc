// The case of one [[data]] entry of a ride-test study: metrics and tables from
// its analysis (include/railopt/runner/kinds/ride_test/ride_test_study.h).
#include <cmath>

#include <railopt/core/units.h>
#include <railopt/ride/iso2631.h>
#include <railopt/runner/kinds/ride_test/ride_test_study.h>
#include <railopt/signal/measured_psd.h>

namespace railopt::runner {
namespace {

// The ISO 2631 1974 exposure times of the 1/3-octave table's boundaries, h: those
// of the thesis' Figures 3.4.4 and 3.4.8 (and of the vehicle model's table).
constexpr double kExposureHours[] = {1.0, 2.5, 8.0};
constexpr const char* kExposureLabels[] = {"1h", "2_5h", "8h"};

void AddMetrics(const signal::TimeHistory& history, const signal::RideTestAnalysis& analysis,
                const signal::RideTestOptions& options, Metrics* metrics) {
  metrics->Add("sample_rate_hz", history.sample_rate_hz);
  metrics->Add("record_s", history.duration_s());
  metrics->Add("welch_resolution_hz", analysis.plan.resolution_hz);
  metrics->Add("welch_segments", analysis.plan.segments);
  metrics->Add("welch_edof", analysis.plan.edof);
  for (const auto& c : analysis.channels) metrics->Add("rms_" + c.column.name, c.rms.rms);
  for (const auto& c : analysis.channels) {
    if (!c.indices) continue;
    const std::string& q = c.column.quantity;
    if (options.iso2631) metrics->Add("iso2631_wd_rms_" + q + "_m_s2", c.indices->wd_rms_m_s2);
    if (options.en12299) metrics->Add("en12299_nmv_" + q, c.indices->nmv);
    if (options.sperling) metrics->Add("sperling_wz_" + q, c.indices->sperling_wz);
  }
}

// The Welch estimates as one measured PSD: the bins of one dof.
signal::MeasuredPsd MeasuredOf(const signal::RideTestAnalysis& analysis,
                               const std::string& source) {
  std::vector<signal::PsdEstimate> estimates;
  for (const auto& c : analysis.channels) estimates.push_back(c.psd);
  return signal::MeasuredPsdFromWelch(estimates, source);
}

// A heading line, then the dof comments a measured-PSD reader takes.
std::vector<std::string> DofComments(const std::string& heading, const signal::WelchPlan& plan) {
  return {heading, "averages = " + std::to_string(plan.segments),
          "edof = " + std::to_string(plan.edof)};
}

// frequency_hz, then each channel's PSD under its own name.
Table PsdTable(const signal::MeasuredPsd& psd, const signal::WelchPlan& plan) {
  Table table;
  table.name = "psd";
  table.comments =
      DofComments("Welch PSD of " + psd.source + ", one-sided, unit^2/Hz of each column", plan);
  table.columns.push_back("frequency_hz");
  table.data.push_back(psd.frequency_hz);
  for (const auto& channel : psd.channels) {
    table.columns.push_back(channel.column.name);
    table.data.push_back(channel.values);
  }
  return table;
}

// frequency_hz, then each channel's chi-square band as Q_lower_U, Q_upper_U (the
// PSD format: unit^2/Hz of U).
Table PsdBandTable(const signal::MeasuredPsd& psd, const signal::WelchPlan& plan, double level) {
  Table table;
  table.name = "psd_band";
  table.comments = DofComments(
      "chi-square band of the Welch PSD, confidence_level = " + std::to_string(level), plan);
  table.columns.push_back("frequency_hz");
  table.data.push_back(psd.frequency_hz);
  for (const auto& channel : psd.channels) {
    const signal::ConfidenceBand band =
        signal::ChiSquareBand(channel.values, std::vector<double>{psd.edof}, level);
    const signal::ColumnName& c = channel.column;
    table.columns.push_back(c.quantity + "_lower_" + c.unit);
    table.data.push_back(band.lower);
    table.columns.push_back(c.quantity + "_upper_" + c.unit);
    table.data.push_back(band.upper);
  }
  return table;
}

// Band centres and edges, band rms per channel, ISO 1974 boundaries.
Table ThirdOctaveTable(const signal::RideTestAnalysis& analysis) {
  Table table;
  table.name = "third_octave";
  table.columns = {"center_hz", "nominal_center_hz", "lower_hz", "upper_hz"};
  table.data.resize(4);
  const auto& bands = analysis.channels.front().rms.third_octave;
  for (const auto& band : bands) {
    table.data[0].push_back(band.center_hz);
    table.data[1].push_back(ride::NominalThirdOctaveCenterHz(band.center_hz));
    table.data[2].push_back(band.lower_hz);
    table.data[3].push_back(band.upper_hz);
  }
  for (const auto& c : analysis.channels) {
    table.columns.push_back(c.column.name);
    table.data.emplace_back();
    for (const auto& band : c.rms.third_octave) table.data.back().push_back(band.rms);
  }
  for (size_t e = 0; e < std::size(kExposureHours); ++e) {
    table.columns.push_back(std::string("iso1974_rc_") + kExposureLabels[e] + "_m/s^2");
    table.data.emplace_back();
    for (const auto& band : bands) {
      const double limit = ride::Iso2631_1974HorizontalLimit(
          band.center_hz, kExposureHours[e], ride::Iso1974Boundary::kReducedComfort);
      table.data.back().push_back(units::FromInternal(limit, "m/s^2"));  // NaN outside 1-80 Hz
    }
  }
  return table;
}

}  // namespace

CaseResult RideTestCase(const RideTestData& data, const signal::TimeHistory& history,
                        const signal::RideTestAnalysis& analysis,
                        const signal::RideTestOptions& options) {
  CaseResult c;
  c.name = data.name;
  c.model_name = "ride-test";
  c.inputs.emplace_back("file", ParameterValue(data.file));
  AddMetrics(history, analysis, options, &c.evaluation.metrics);
  const signal::MeasuredPsd psd = MeasuredOf(analysis, data.file);
  c.evaluation.tables.push_back(PsdTable(psd, analysis.plan));
  c.evaluation.tables.push_back(PsdBandTable(psd, analysis.plan, options.confidence_level));
  c.evaluation.tables.push_back(ThirdOctaveTable(analysis));
  return c;
}

}  // namespace railopt::runner
