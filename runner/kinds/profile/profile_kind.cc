// Kind "profile": wheel/rail contact data to the effective conicity (eq 2.3.1)
// and contact-angle constant (eq 2.3.2) (runner/kinds/profile/profile_study.h).
#include "profile_study.h"
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/study/study_kind.h>

namespace railopt::runner {
namespace {

class ProfileKind final : public TypedStudyKind<ProfileSpec> {
 public:
  std::string_view name() const override { return "profile"; }
  std::string_view description() const override {
    return "wheel/rail profile data to effective conicity and contact-angle constant";
  }

  std::unique_ptr<StudySpec> Parse(const StudySource& source,
                                   const RunOptions& options) const override {
    return ParseProfileStudy(source, options);
  }

  StudyResult RunSpec(const ProfileSpec& spec, const RunOptions& /*options*/) const override {
    return RunProfileStudy(spec);
  }

  std::unique_ptr<report::KindReport> MakeReport() const override {
    return report::MakeProfileReport();
  }
};

}  // namespace

RAILOPT_REGISTER_STUDY_KIND(ProfileKind);

}  // namespace railopt::runner
