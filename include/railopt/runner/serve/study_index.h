// The dashboard's index: every study folder under the folders `railopt serve`
// was given, found by its case database (cases.sqlite), with its kind, status,
// evaluations, rate, elapsed time and, for a budgeted study, its ETA. Reads
// each database without writing into its folder (CaseReader::OpenToRead).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <railopt/runner/record/recorder.h>

namespace railopt::runner::serve {

inline constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

struct StudyEntry {
  std::string id;         // stable in URLs: a digest of the folder's absolute path
  std::string directory;  // absolute
  bool is_study = false;  // the folder holds a cases.sqlite
  std::string error;      // the database cannot be read (damaged, foreign): why
  std::string note;       // not a study: what the folder is
  std::string kind;       // pareto, optimize, sweep, ...
  std::string name;       // the study file's stem
  // running: a process holds the folder's lock; complete: the study recorded
  // its end; stopped: it stopped early (interrupted, its wall-time budget
  // spent) and `railopt resume` continues it; failed: it ended without
  // recording its end (killed, crashed), and `railopt resume` continues it.
  std::string status;
  std::string recorded_status;  // the database's own word (running, complete, interrupted, ...)
  std::int64_t evaluations = 0;
  std::int64_t expected_evaluations = 0;  // the study's budget of evaluations; 0: none known
  double max_wall_time_s = 0.0;           // its wall-time budget; 0: none
  double elapsed_s = kUnknown;            // of its latest run
  double evaluations_per_s = kUnknown;    // of its latest run
  double eta_s = kUnknown;                // running and budgeted only
};

// The status the dashboard shows (StudyEntry::status) for a study whose
// database records `recorded` (none: absent or not a word railopt writes)
// while a process does or does not hold its folder's lock.
std::string DashboardStatus(std::optional<StudyStatus> recorded, bool lock_held);

// The folder's id in URLs.
std::string FolderId(const std::string& directory);

// One study folder (holding cases.sqlite). A damaged database is an entry
// with its `error`, never an exception.
StudyEntry ReadStudyEntry(const std::string& directory);

// Every study folder under `roots` (each root itself, then its subfolders
// down to a few levels, hidden ones skipped), in path order; a root holding
// no study is one entry that says so.
std::vector<StudyEntry> IndexStudies(const std::vector<std::string>& roots);

// The study folders under `roots`, as IndexStudies finds them (no reading).
std::vector<std::string> FindStudyFolders(const std::vector<std::string>& roots);

}  // namespace railopt::runner::serve
