// Kind "evaluate": one evaluation of a model study (include/railopt/runner/study/study_file.h).
#include <filesystem>

#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/study/study_kind.h>

namespace railopt::runner {
namespace {

struct EvaluateSpec final : StudySpec {
  explicit EvaluateSpec(ResolvedModel model) : resolved(std::move(model)) {}
  ResolvedModel resolved;
};

class EvaluateKind final : public TypedStudyKind<EvaluateSpec> {
 public:
  std::string_view name() const override { return "evaluate"; }
  std::string_view description() const override { return "one evaluation of a model study"; }
  bool is_single_evaluation() const override { return true; }

  std::unique_ptr<StudySpec> Parse(const StudySource& source,
                                   const RunOptions& options) const override {
    const ModelStudy study = LoadModelStudy(source.path);
    auto spec = std::make_unique<EvaluateSpec>(Resolve(study, options.overrides));
    spec->name = study.name;
    spec->title = study.description;
    return spec;
  }

  StudyResult RunSpec(const EvaluateSpec& spec, const RunOptions& options) const override {
    StudyResult result;
    result.cases.push_back(EvaluateCase(spec.name, spec.resolved, options));
    return result;
  }

  std::unique_ptr<report::KindReport> MakeReport() const override {
    return report::MakeEvaluateReport();
  }
};

}  // namespace

RAILOPT_REGISTER_STUDY_KIND(EvaluateKind);

}  // namespace railopt::runner
