// The counting behind a reproduce study's headline: distinct thesis figures
// (rows sharing a `figure` id count once), how many are reproduced within
// tolerance, how many are reported as not reproduced, and how many the study
// does not attempt; identities, derived figures and diagnostics apart.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <railopt/runner/kinds/reproduce/reproduce_result.h>

namespace railopt::runner {

std::string_view FigureClassName(FigureClass figure_class);
// "thesis", "identity", "derived" or "diagnostic"; nullopt otherwise.
std::optional<FigureClass> ParseFigureClass(std::string_view text);

// A row's computed value from its case's metric and, for a ratio or a
// reduction, the reference case's (NaN when either is not finite).
double CombinedValue(Comparison comparison, double value, double reference);

struct FigureTally {
  size_t figures = 0;         // distinct thesis-class figures
  size_t reproduced = 0;      // every asserted row within tolerance
  size_t not_reproduced = 0;  // every row `reproduced = false`
  size_t outside = 0;         // an asserted row outside tolerance (the study fails)
  size_t not_attempted = 0;   // [[not_attempted]] entries
  size_t thesis_rows = 0;
  size_t identity_rows = 0;
  size_t derived_rows = 0;
  size_t diagnostic_rows = 0;
};

FigureTally TallyFigures(const std::vector<Expectation>& rows, size_t not_attempted);

// "N distinct thesis figures: a reproduced within tolerance, b not reproduced
// (each with a tested explanation), c not attempted; ..." in one sentence.
std::string HeadlineText(const FigureTally& tally);

// A row's status: "ok" or "OUTSIDE" (asserted), "not reproduced", and for a
// diagnostic row "matches" or "does not match". The JSON rows carry it.
std::string_view RowStatus(const Expectation& row);

// The row's figure id: `figure` when given, else source, case and metric.
std::string FigureId(const Expectation& row);

}  // namespace railopt::runner
