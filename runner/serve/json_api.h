// The dashboard's JSON documents (GET /api/...; docs/dashboard.md gives their
// shapes): the index of study folders and one study's entry. A number not
// known (an ETA without a budget) is null.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <railopt/runner/record/recorder.h>
#include <railopt/runner/serve/study_index.h>

namespace railopt::runner::serve {

// {"id", "directory", "is_study", "error", "note", "kind", "name", "status",
// "recorded_status", "evaluations", "expected_evaluations", "max_wall_time_s",
// "elapsed_s", "evaluations_per_s", "eta_s", "has_report"}.
nlohmann::json EntryJson(const StudyEntry& entry);
// {"read_only": true, "studies": [EntryJson...]}.
nlohmann::json IndexJson(const std::vector<StudyEntry>& entries);
// {"error": message}.
nlohmann::json ErrorJson(const std::string& message);

// `text` as a whole number >= 0; UserError naming `key` otherwise.
std::int64_t WholeNumber(const std::string& key, const std::string& text);

// The cases query of GET /api/study/ID/cases: where, order, desc (1/0), offset
// and limit (1..500, default 50). UserError for a number that is not one.
CaseQuery QueryFromParameters(const std::multimap<std::string, std::string>& parameters);

}  // namespace railopt::runner::serve
