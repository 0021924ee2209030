// Fuzz target: `railopt cases DIR --where COND`, the condition given to
// runner::CaseReader::Cases and the table printed from its result, over a small
// study folder recorded once at start-up (inputs with dotted names, metrics,
// every status, a failure reason).
#include <memory>

#include "harness.h"
#include "temp_dir.h"
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/case_listing.h>

namespace {

namespace runner = railopt::runner;

runner::RecordedCase Case(int i) {
  runner::RecordedCase c;
  const double x = i / 8.0;
  c.point = {x, 1.0 - x};
  c.inputs = {{"control.gain", 10.0 * x}, {"actuator.volume_in3", 2.0 + x}};
  c.metrics.Add("rms_front_accel_g", 0.01 * i);
  c.metrics.Add("stroke_in", 0.5 - x);
  c.objective = 0.01 * i;
  c.objectives = {0.01 * i, 0.5 - x};
  c.constraints = {x - 0.5};
  c.status = i % 3 == 0 ? railopt::EvaluationStatus::kUnstable : railopt::EvaluationStatus::kOk;
  if (c.status != railopt::EvaluationStatus::kOk) c.reason = "an eigenvalue with Re > 0";
  c.wall_time_s = 0.001 * i;
  return c;
}

const runner::CaseReader& Reader() {
  static const railopt::fuzz::TempDir dir("railopt-fuzz-cases");
  static const auto* reader = [] {
    runner::RecorderMetadata metadata;
    metadata.study_path = dir.path() + "/sweep.toml";
    metadata.study_text = "[study]\nkind = \"sweep\"\n";
    metadata.study_hash = runner::ContentHash(metadata.study_text);
    metadata.code_version = "fuzz";
    metadata.kind = "sweep";
    {
      auto recorder = runner::CaseRecorder::Create(dir.path(), metadata, false);
      for (int i = 0; i < 8; ++i) recorder->Record(Case(i));
      recorder->Flush();
    }
    return runner::CaseReader::Open(dir.path()).release();
  }();
  return *reader;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const runner::CaseReader& reader = Reader();
  railopt::fuzz::AcceptUserErrors([&] {
    const auto cases = reader.Cases(std::string(railopt::fuzz::Text(data, size)));
    (void)runner::CasesTable(cases, false);
    (void)runner::CasesTable(cases, true);
  });
  return 0;
}
