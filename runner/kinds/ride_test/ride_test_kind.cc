// Kind "ride-test": measured time histories to PSDs, rms, 1/3-octave band rms
// and comfort indices (include/railopt/runner/kinds/ride_test/ride_test_study.h,
// docs/study-files.md).
#include <railopt/runner/kinds/ride_test/ride_test_study.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/study/study_kind.h>

namespace railopt::runner {
namespace {

class RideTestKind final : public TypedStudyKind<RideTestSpec> {
 public:
  std::string_view name() const override { return "ride-test"; }
  std::string_view description() const override {
    return "measured time histories to Welch PSDs, 1/3-octave rms and comfort indices";
  }

  std::unique_ptr<StudySpec> Parse(const StudySource& source,
                                   const RunOptions& options) const override {
    return ParseRideTest(source, options);
  }

  StudyResult RunSpec(const RideTestSpec& spec, const RunOptions& options) const override {
    return RunRideTest(spec, options);
  }

  std::unique_ptr<report::KindReport> MakeReport() const override {
    return report::MakeRideTestReport();
  }
};

}  // namespace

RAILOPT_REGISTER_STUDY_KIND(RideTestKind);

}  // namespace railopt::runner
