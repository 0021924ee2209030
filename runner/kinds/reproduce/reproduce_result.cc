#include <railopt/runner/kinds/reproduce/reproduce_result.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include <railopt/core/format.h>
#include <railopt/runner/base/json_values.h>
#include <railopt/runner/kinds/reproduce/figure_tally.h>
#include <railopt/runner/kinds/reproduce/reproduction_markdown.h>

namespace railopt::runner {

double Expectation::difference_pct() const {
  if (thesis == 0.0) return computed == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return 100.0 * (computed - thesis) / std::fabs(thesis);
}

bool Expectation::within() const {
  return std::isfinite(computed) && std::fabs(difference_pct()) <= tolerance_pct;
}

void ReproduceResult::AddJson(nlohmann::json& document) const {
  if (expectations.empty()) return;  // a study of no rows writes none of the three
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& e : expectations) {
    nlohmann::json row = {{"case", e.case_name},
                          {"metric", e.metric},
                          {"compared", ComparedQuantity(e)},
                          {"thesis", e.thesis},
                          {"computed", NumberJson(e.computed)},
                          {"difference_pct", NumberJson(e.difference_pct())},
                          {"tolerance_pct", e.tolerance_pct},
                          {"asserted", e.asserted},
                          {"within", e.within()},
                          {"status", RowStatus(e)},
                          {"source", e.source},
                          {"reason", e.reason},
                          {"figure", FigureId(e)},
                          {"class", FigureClassName(e.figure_class)}};
    if (!e.reference_case.empty()) row["reference_case"] = e.reference_case;
    rows.push_back(std::move(row));
  }
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& n : not_attempted) {
    skipped.push_back({{"source", n.source}, {"figure", n.figure}, {"reason", n.reason}});
  }
  const FigureTally t = TallyFigures(expectations, not_attempted.size());
  nlohmann::json figures = {{"distinct", t.figures},
                            {"reproduced", t.reproduced},
                            {"not_reproduced", t.not_reproduced},
                            {"outside", t.outside},
                            {"not_attempted", t.not_attempted},
                            {"identity_rows", t.identity_rows},
                            {"derived_rows", t.derived_rows},
                            {"diagnostic_rows", t.diagnostic_rows},
                            {"headline", HeadlineText(t)}};
  document["expectations"] = rows;
  document["not_attempted"] = skipped;
  document["figures"] = figures;
}

// The comparison: failed cases, rows outside their tolerance, the headline.
std::string ReproduceResult::Text(const StudyResult& result) const {
  std::ostringstream out;
  size_t failed = 0;
  for (const auto& c : result.cases) {
    if (!c.evaluation.ok()) {
      ++failed;
      out << "case '" << c.name << "' failed: " << ToString(c.evaluation.status) << ": "
          << c.evaluation.reason << "\n";
    }
  }
  for (const auto& e : expectations) {
    if (e.decides_success() && !e.within()) {
      out << "outside tolerance: " << e.case_name << " / " << ComparedQuantity(e) << ": thesis "
          << ReportNumber(e.thesis) << ", computed " << ReportNumber(e.computed) << " ("
          << ReportNumber(e.difference_pct(), 3) << " %, tolerance "
          << ReportNumber(e.tolerance_pct, 3) << " %)\n";
    }
  }
  out << result.cases.size() << " cases (" << failed << " failed); "
      << HeadlineText(TallyFigures(expectations, not_attempted.size())) << "; "
      << ReportNumber(result.wall_time_s, 3) << " s\n";
  return out.str();
}

void ReproduceResult::WriteFiles(
    const StudyResult& result, const std::string& command,
    const std::function<void(const std::string&, const std::string&)>& write) const {
  write(report_file, ReproductionMarkdown(result, *this, command));
}

bool ReproduceResult::success() const {
  for (const auto& e : expectations) {
    if (e.decides_success() && !e.within()) return false;
  }
  return true;
}

const ReproduceResult* ReproductionOf(const StudyResult& result) {
  return dynamic_cast<const ReproduceResult*>(result.kind_result.get());
}

}  // namespace railopt::runner
