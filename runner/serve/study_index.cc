#include <railopt/runner/serve/study_index.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include <railopt/core/error.h>
#include <railopt/runner/record/folder_lock.h>
#include <railopt/runner/record/recorder.h>

namespace railopt::runner::serve {
namespace {

namespace fs = std::filesystem;

// Subfolders below a root searched for studies: a study's own folder, a folder
// of studies and one of campaigns of studies.
constexpr int kSearchDepth = 3;

// An absolute folder path without a trailing separator ("studies/" and
// "studies" are one folder).
fs::path NormalFolder(const std::string& path) {
  std::error_code error;
  fs::path folder = fs::absolute(path, error).lexically_normal();
  if (folder.has_parent_path() && folder.filename().empty()) folder = folder.parent_path();
  return folder;
}

double UnixNowS() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The recorder's time stamps are Julian days (UTC).
double UnixSFromJulianDay(double julian_day) { return (julian_day - 2440587.5) * 86400.0; }

void Search(const fs::path& folder, int depth, std::set<std::string>* found) {
  std::error_code error;
  if (fs::is_regular_file(folder / "cases.sqlite", error)) found->insert(folder.string());
  if (depth >= kSearchDepth) return;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.' || !it->is_directory(error)) continue;
    Search(it->path(), depth + 1, found);
  }
}

// The latest run's start, budgets and rate (the state "run" a study records
// when it starts; an older database has none: then from the first case).
void ReadRate(const CaseReader& reader, bool running, StudyEntry* e) {
  double started_s = kUnknown;
  std::int64_t cases_at_start = 0;
  if (const auto run = reader.State("run")) {
    const nlohmann::json j = nlohmann::json::parse(*run, nullptr, false);
    if (j.is_object()) {
      started_s = j.value("started_at_unix_s", kUnknown);
      cases_at_start = j.value("cases_at_start", std::int64_t{0});
      e->expected_evaluations = j.value("expected_evaluations", std::int64_t{0});
      e->max_wall_time_s = j.value("max_wall_time_s", 0.0);
    }
  }
  if (e->evaluations == 0) return;
  const auto last = reader.Outcomes(e->evaluations - 1, 1);
  if (!(started_s > 0.0)) {
    const auto first = reader.Outcomes(0, 1);
    if (!first.empty() && first.front().recorded_at > 0.0)
      started_s = UnixSFromJulianDay(first.front().recorded_at);
  }
  const double end_s = running ? UnixNowS()
                       : !last.empty() && last.front().recorded_at > 0.0
                           ? UnixSFromJulianDay(last.front().recorded_at)
                           : kUnknown;
  e->elapsed_s = end_s - started_s;
  if (!(e->elapsed_s > 0.0)) return;
  e->evaluations_per_s = static_cast<double>(e->evaluations - cases_at_start) / e->elapsed_s;
  if (!running || !(e->evaluations_per_s > 0.0)) return;
  if (e->expected_evaluations > 0) {
    e->eta_s =
        static_cast<double>(std::max<std::int64_t>(0, e->expected_evaluations - e->evaluations)) /
        e->evaluations_per_s;
  }
  if (e->max_wall_time_s > 0.0) {
    const double left = std::max(0.0, e->max_wall_time_s - e->elapsed_s);
    e->eta_s = std::isnan(e->eta_s) ? left : std::min(e->eta_s, left);
  }
}

}  // namespace

std::string DashboardStatus(std::optional<StudyStatus> recorded, bool lock_held) {
  if (lock_held) return "running";
  if (recorded == StudyStatus::kComplete) return "complete";
  if (recorded == StudyStatus::kInterrupted || recorded == StudyStatus::kBudgetSpent)
    return "stopped";
  return "failed";
}

std::string FolderId(const std::string& directory) {
  return ContentHash(NormalFolder(directory).string()).substr(0, 12);
}

StudyEntry ReadStudyEntry(const std::string& directory) {
  StudyEntry e;
  e.directory = NormalFolder(directory).string();
  e.id = FolderId(e.directory);
  e.is_study = true;
  e.name = fs::path(e.directory).filename().string();
  // Before the database: a study that ends between the two reads then shows
  // as failed for one refresh rather than as running for ever.
  const bool lock_held = FolderLockHeld(e.directory);
  try {
    const auto reader = CaseReader::OpenToRead(e.directory);
    const RecorderMetadata meta = reader->metadata();
    e.kind = meta.kind;
    if (!meta.study_path.empty()) e.name = fs::path(meta.study_path).stem().string();
    e.recorded_status = reader->State("status").value_or("");
    e.status = DashboardStatus(ParseStudyStatus(e.recorded_status), lock_held);
    e.evaluations = reader->LastId();
    ReadRate(*reader, lock_held, &e);
  } catch (const UserError& error) {
    e.error = error.what();
    e.status = lock_held ? "running" : "unreadable";
  }
  return e;
}

std::vector<std::string> FindStudyFolders(const std::vector<std::string>& roots) {
  std::set<std::string> found;
  for (const auto& root : roots) {
    std::error_code error;
    const fs::path folder = NormalFolder(root);
    if (fs::is_directory(folder, error)) Search(folder, 0, &found);
  }
  return {found.begin(), found.end()};
}

std::vector<StudyEntry> IndexStudies(const std::vector<std::string>& roots) {
  std::vector<StudyEntry> entries;
  for (const auto& folder : FindStudyFolders(roots)) entries.push_back(ReadStudyEntry(folder));
  for (const auto& root : roots) {
    std::error_code error;
    const std::string folder = NormalFolder(root).string();
    const bool holds_study = std::any_of(entries.begin(), entries.end(), [&](const StudyEntry& e) {
      return e.directory == folder || e.directory.rfind(folder + "/", 0) == 0;
    });
    if (holds_study) continue;
    StudyEntry e;
    e.directory = folder;
    e.id = FolderId(folder);
    e.name = fs::path(folder).filename().string();
    e.status = "not a study";
    e.note = fs::is_directory(folder, error)
                 ? "not a study folder: no cases.sqlite in it or in its subfolders"
                 : "no such folder";
    entries.push_back(e);
  }
  return entries;
}

}  // namespace railopt::runner::serve
