#include <cmath>
#include <limits>
#include <map>

#include <railopt/runner/kinds/reproduce/figure_tally.h>

namespace railopt::runner {

std::string_view FigureClassName(FigureClass figure_class) {
  switch (figure_class) {
    case FigureClass::kThesis:
      return "thesis";
    case FigureClass::kIdentity:
      return "identity";
    case FigureClass::kDerived:
      return "derived";
    case FigureClass::kDiagnostic:
      return "diagnostic";
  }
  return "thesis";
}

std::optional<FigureClass> ParseFigureClass(std::string_view text) {
  for (FigureClass c : {FigureClass::kThesis, FigureClass::kIdentity, FigureClass::kDerived,
                        FigureClass::kDiagnostic}) {
    if (FigureClassName(c) == text) return c;
  }
  return std::nullopt;
}

double CombinedValue(Comparison comparison, double value, double reference) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(value)) return nan;
  if (comparison == Comparison::kValue) return value;
  if (!std::isfinite(reference) || reference == 0.0) return nan;
  if (comparison == Comparison::kRatio) return value / reference;
  return 100.0 * (reference - value) / reference;
}

std::string_view RowStatus(const Expectation& row) {
  if (row.figure_class == FigureClass::kDiagnostic) {
    return row.within() ? "matches" : "does not match";
  }
  if (!row.asserted) return "not reproduced";
  return row.within() ? "ok" : "OUTSIDE";
}

std::string FigureId(const Expectation& row) {
  if (!row.figure.empty()) return row.figure;
  return row.source + " | " + row.case_name + " | " + row.metric;
}

FigureTally TallyFigures(const std::vector<Expectation>& rows, size_t not_attempted) {
  FigureTally tally;
  tally.not_attempted = not_attempted;
  struct Figure {
    bool any_asserted = false;
    bool any_outside = false;
  };
  std::map<std::string, Figure> figures;
  for (const auto& row : rows) {
    switch (row.figure_class) {
      case FigureClass::kIdentity:
        ++tally.identity_rows;
        continue;
      case FigureClass::kDerived:
        ++tally.derived_rows;
        continue;
      case FigureClass::kDiagnostic:
        ++tally.diagnostic_rows;
        continue;
      case FigureClass::kThesis:
        ++tally.thesis_rows;
        break;
    }
    Figure& figure = figures[FigureId(row)];
    if (row.asserted) {
      figure.any_asserted = true;
      figure.any_outside = figure.any_outside || !row.within();
    }
  }
  tally.figures = figures.size();
  for (const auto& [id, figure] : figures) {
    if (!figure.any_asserted) {
      ++tally.not_reproduced;
    } else if (figure.any_outside) {
      ++tally.outside;
    } else {
      ++tally.reproduced;
    }
  }
  return tally;
}

std::string HeadlineText(const FigureTally& t) {
  std::string text = std::to_string(t.figures) +
                     " distinct thesis figures: " + std::to_string(t.reproduced) +
                     " reproduced within tolerance, " + std::to_string(t.not_reproduced) +
                     " not reproduced (each with a tested explanation), " +
                     std::to_string(t.not_attempted) + " not attempted";
  if (t.outside > 0) text += ", " + std::to_string(t.outside) + " OUTSIDE tolerance";
  text += "; listed apart: " + std::to_string(t.identity_rows) + " identities, " +
          std::to_string(t.derived_rows) + " derived figures, " +
          std::to_string(t.diagnostic_rows) + " diagnostic rows";
  return text;
}

}  // namespace railopt::runner
