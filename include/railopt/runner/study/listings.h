// What `railopt models`, `railopt keys` and `railopt cases` print with --json:
// machine-readable documents, each stamped with railopt_version and
// format_version (include/railopt/runner/base/version_info.h; docs/cli.md gives the shapes).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/study_file.h>

namespace railopt::runner {

// The registered models, one line each: name and description.
std::string ModelsListing();
// {"models": [{"name": ..., "description": ...}, ...]}
nlohmann::json ModelsJson();

// {"model": ..., "keys": [{"key", "value", "unit", "range", "source", "description", ...}]}
// The value is in the key's unit; "source" is "default" or FILE:LINE.
nlohmann::json KeysJson(const ResolvedModel& resolved);

// One recorded case: {"id", "status", "reason", "inputs": {...}, "metrics": {...},
// "objective"/"objectives", "constraints", "wall_time_s", "thread"}.
nlohmann::json RecordedCaseJson(const RecordedCase& recorded);
// {"cases": [RecordedCaseJson...]}
nlohmann::json CasesJson(const std::vector<RecordedCase>& cases);

}  // namespace railopt::runner
