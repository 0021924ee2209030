// Kind "identify": model parameters fitted to measured output PSDs
// (include/railopt/runner/kinds/identify/identify_study.h, docs/identification.md).
#include <railopt/runner/kinds/identify/identify_study.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/study/study_kind.h>

namespace railopt::runner {
namespace {

class IdentifyKind final : public StudyKind {
 public:
  std::string_view name() const override { return "identify"; }
  std::string_view description() const override {
    return "model parameters fitted to measured PSDs (Ceres)";
  }

  // The identification reads its study file as it sets up the fit: all of it is
  // checked before the first model evaluation.
  std::unique_ptr<StudySpec> Parse(const StudySource& /*source*/,
                                   const RunOptions& /*options*/) const override {
    return std::make_unique<StudySpec>();  // ParseStudy sets the source
  }

  StudyResult Run(const StudySpec& spec, const RunOptions& options) const override {
    return RunIdentify(spec.source.path, options);
  }

  // An identification reports its fit as cases and tables.
  std::unique_ptr<report::KindReport> MakeReport() const override {
    return report::MakeEvaluateReport();
  }
};

}  // namespace

RAILOPT_REGISTER_STUDY_KIND(IdentifyKind);

}  // namespace railopt::runner
