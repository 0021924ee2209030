// Measured PSDs from CSV: the data of an `identify` study.
//
// File convention (docs/signal.md "Measured PSDs"):
//   # Amcoach 80 mph, HP analyzer
//   # averages = 20        <- independent averages (optional if the caller gives them)
//   # edof = 40            <- optional: chi-square degrees of freedom per bin
//   frequency_hz,front_accel_g,rear_accel_g
//   0.2,1.3e-4,2.1e-4
// Frequency strictly increasing and >= 0. Each PSD column "<quantity>_<unit>" (or,
// on request, a unitless "<quantity>": MeasuredPsdReadOptions) is a
// ONE-SIDED density PER HZ in unit^2/Hz ("front_accel_g": g^2/Hz); values finite
// and >= 0.
// Degrees of freedom: the edof comment if present, else 2 x averages (each
// independent average of a periodogram bin is chi-square with 2 dof).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <railopt/ride/spectrum.h>
#include <railopt/signal/time_history.h>
#include <railopt/signal/welch.h>

namespace railopt::signal {

struct MeasuredPsd {
  std::string source;
  int header_line = 0;
  std::vector<double> frequency_hz;  // Hz, strictly increasing, >= 0
  std::vector<int> lines;            // 1-based file line of each frequency
  std::vector<Channel> channels;     // values: one-sided psd in column.unit^2/Hz
  double averages = 0.0;             // independent averages (>= 1)
  double edof = 0.0;                 // chi-square degrees of freedom of each bin (> 0)

  // The column whose name or quantity is `name`; nullptr if none.
  const Channel* Find(std::string_view name) const;
};

struct MeasuredPsdReadOptions {
  // Number of independent averages from the caller (the study's `averages`). When
  // the file also has "# averages = N", both must agree; when neither gives it,
  // reading fails.
  std::optional<double> averages;
  // Accept PSD columns named without a unit: a name with no '_' at all ("front")
  // is kept with an empty column.unit (and a dimensionless parsed unit); the
  // caller says what unit it is in (an identification: the unit of the model
  // output the column is mapped to, squared, per Hz). A name with a '_' must
  // still end in a known unit, so that a misspelt unit is never taken for none.
  bool allow_unitless = false;
  bool IsValid(std::string* error) const;
};

// Throws CsvError naming file, line and column for: first column not
// "frequency_<unit>" with a frequency unit (Hz), a PSD column without a known unit,
// no PSD column, frequency not strictly increasing or negative, a negative PSD,
// the averages missing, not a number >= 1, or in conflict with the caller's, a bad
// edof, fewer than 2 frequencies; and everything ParseCsvTable rejects.
MeasuredPsd ParseMeasuredPsdCsv(std::string_view text, const std::string& file,
                                const MeasuredPsdReadOptions& options = {});
MeasuredPsd ReadMeasuredPsdCsv(const std::string& path, const MeasuredPsdReadOptions& options = {});

// The PSD a caller asks for by "<quantity>_<unit>", converted to unit^2/Hz of that
// unit (the conversion factor squared). Throws CsvError when the quantity is missing
// or its unit has another dimension.
ride::Spectrum PsdSpectrum(const MeasuredPsd& psd, std::string_view name_with_unit);

// Welch estimates of one plan (e.g. WelchPsd of a synthetic ride test) as a
// MeasuredPsd, the form an identification consumes: the bins from the first reliable
// one (PsdEstimate::first_reliable_bin) to the last below Nyquist, so every bin has
// the same dof (averages = segments, edof = plan.edof). Each estimate's name must be
// "<quantity>_<unit>" and all must share one plan (checked).
MeasuredPsd MeasuredPsdFromWelch(const std::vector<PsdEstimate>& estimates,
                                 const std::string& source);

// Writes PSD columns in the format above: "# averages", "# edof", the comments,
// then frequency_hz and one column per name (values with 10 significant digits).
// names[i] labels psd[i] ("front_accel_g"); every psd[i] has frequency_hz.size()
// values (checked).
void WriteMeasuredPsdCsv(const std::string& path, const std::vector<double>& frequency_hz,
                         const std::vector<std::string>& names,
                         const std::vector<std::vector<double>>& psd, double averages, double edof,
                         const std::vector<std::string>& comments = {});

}  // namespace railopt::signal
