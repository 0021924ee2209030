// A reproduce study's own result: each thesis figure against what the physics
// computes, the figures not attempted, and the markdown report's file name.
#pragma once

#include <string>
#include <vector>

#include <railopt/runner/study/run.h>

namespace railopt::runner {

// What a row of a reproduce study counts as (study-file key `class`): only
// thesis rows count in the headline; identities (0.9 in^2 = kf x 3000 lb),
// railopt's own derivations from a thesis percentage, and diagnostics (a
// hypothesis tested with another option or definition) are listed apart.
enum class FigureClass { kThesis, kIdentity, kDerived, kDiagnostic };

// How a row's computed value is formed from its case's metric: the value
// itself, its ratio to another case's (`ratio_to`), or the percent reduction
// from another case's (`reduction_from`).
enum class Comparison { kValue, kRatio, kReductionPct };

// One thesis figure against the computed value (kind "reproduce").
struct Expectation {
  std::string case_name;
  std::string metric;
  double thesis = 0.0;
  double computed = 0.0;       // NaN when the case failed or lacks the metric
  double tolerance_pct = 0.0;  // relative, of the thesis value
  std::string source;          // "Table 4.5.4"
  std::string reason;          // why this tolerance / why not reproduced
  bool asserted = true;        // false: `reproduced = false`, reported only
  // The distinct printed figure this row compares: rows that compare the same
  // number of the same thesis run share it, and the headline counts it once.
  std::string figure;
  FigureClass figure_class = FigureClass::kThesis;
  Comparison comparison = Comparison::kValue;
  std::string reference_case;  // ratio_to / reduction_from
  double difference_pct() const;
  bool within() const;
  // Whether the row decides the study's success: an asserted row that is not a
  // diagnostic (a hypothesis test reports whether it matches, either way).
  bool decides_success() const { return asserted && figure_class != FigureClass::kDiagnostic; }
};

// A figure the thesis gives that no row compares (`[[not_attempted]]`).
struct NotAttempted {
  std::string source;
  std::string figure;
  std::string reason;
};

// The rows of a reproduce study (StudyResult::kind_result): its JSON entries
// ("expectations", "not_attempted", "figures"), its comparison text and its
// markdown report.
class ReproduceResult final : public KindResult {
 public:
  std::vector<Expectation> expectations;
  std::vector<NotAttempted> not_attempted;
  std::string report_file;  // file name of the markdown report in --out

  void AddJson(nlohmann::json& document) const override;
  std::string Text(const StudyResult& result) const override;
  void WriteFiles(
      const StudyResult& result, const std::string& command,
      const std::function<void(const std::string&, const std::string&)>& write) const override;
  // Every asserted row that decides success within its tolerance.
  bool success() const override;
};

// The reproduce part of a result; nullptr for a result of another kind.
const ReproduceResult* ReproductionOf(const StudyResult& result);

}  // namespace railopt::runner
