// --set on a study file's own keys: `--set optimizer.seed=2` changes the
// study's [optimizer] table as if the file said so, while model keys
// (`--set actuator.kind=cylinder`) keep reaching the model (docs/cli.md,
// "--set"). Internal to runner/.
#pragma once

#include <toml++/toml.h>

#include <railopt/runner/study/run.h>
#include <railopt/runner/study/study_kind.h>

namespace railopt::runner {

// `options` with every override of the study's own tables moved from
// `overrides` to `study_overrides`: a key whose first part names a table of
// the study file other than [study], in a study of a kind other than the
// single evaluation (whose tables are model keys). Idempotent.
RunOptions WithStudyOverrides(const StudySource& source, const RunOptions& options);

// The study file's root table with options.study_overrides applied; a value
// set so names the command line in its errors.
toml::table ParseStudyRoot(const StudySource& source, const RunOptions& options);

}  // namespace railopt::runner
