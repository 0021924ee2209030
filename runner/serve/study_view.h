// One study's page on the dashboard: its progress, kept up as cases come in
// (each request reads only the cases recorded since the one before), the
// figures of its report kind (runner/report: the same plots as `railopt
// report`, over every evaluation or, above the cloud's cap, an even sample of
// them with the whole front), and its cases, paged and filtered. Every read
// opens the database without writing into the folder (CaseReader::OpenToRead)
// and closes it before the request ends, so no read transaction outlives a
// request and the writer's checkpoints are never held back.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "progress_history.h"
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/report/study_folder.h>

namespace railopt::runner::serve {

// Evaluations drawn in the clouds at most: a study with more draws every
// 2^k-th case (and every case of its front). While the study runs, fewer:
// the figures are drawn again as it goes, and each drawing (here and in the
// browser) costs in proportion to its points, taken from the study's cores.
inline constexpr std::int64_t kCloudCases = 20000;
inline constexpr std::int64_t kLiveCloudCases = 5000;
// While the study runs, its figures are drawn again at most every
// max(kFiguresMinIntervalS, kFiguresCostFactor x their drawing time): the
// drawing then takes at most 1 % of a core.
inline constexpr double kFiguresMinIntervalS = 30.0;
inline constexpr double kFiguresCostFactor = 100.0;

class StudyView {
 public:
  explicit StudyView(std::string directory) : directory_(std::move(directory)) {}

  // {"entry": the index entry, "counts", "progress": {"label", "current",
  // "svg"}, "figures_version"}; {"entry", "error"} for a damaged database.
  nlohmann::json State();
  // {"version", "evaluations", "html", "sampled", "stride", "render_s"}: the
  // kind's report sections over the evaluations so far (cached: drawn again
  // only when cases came in, and while the study runs at most as often as
  // kFiguresMinIntervalS says); only {"version"} when `have` is the version
  // current.
  nlohmann::json Figures(std::int64_t have);
  // {"matching", "offset", "columns", "cases": [RecordedCaseJson...]}.
  // UserError for a bad condition or column (the message for the page).
  nlohmann::json Cases(const CaseQuery& query);
  // {"case": RecordedCaseJson}; UserError when there is no such case.
  nlohmann::json Case(std::int64_t id);

 private:
  // Reads the outcomes of the cases after scanned_ into the progress. Needs mutex_.
  void Refresh(const CaseReader& reader);
  // Reads the sample's cases after sampled_to_ (every stride_-th id: ids are
  // 1, 2, ... with none deleted), at most `cap` cases over the study.
  void CatchUpSample(const CaseReader& reader, std::int64_t cap);
  void Reset();
  std::string RenderFigures(const CaseReader& reader);

  const std::string directory_;
  std::mutex mutex_;
  std::optional<report::StudyFolder> folder_;  // the outline: study file, kind, goals
  std::string folder_status_;                  // the recorded status when it was read
  std::optional<ProgressHistory> progress_;
  std::int64_t scanned_ = 0;
  std::string progress_svg_;  // of progress_ at progress_svg_at_ cases
  std::int64_t progress_svg_at_ = -1;
  std::int64_t stride_ = 1;           // the sample's cases: id % stride_ == 0
  std::int64_t sampled_to_ = 0;       // the sample holds its cases up to this id
  std::vector<RecordedCase> sample_;  // in id order
  std::string figures_;
  std::int64_t figures_version_ = -1;     // counts the drawings of figures_
  std::int64_t figures_evaluations_ = 0;  // the evaluations figures_ shows
  bool figures_live_ = false;             // drawn while the study ran
  std::chrono::steady_clock::time_point figures_at_{};
  double render_s_ = 0.0;
};

}  // namespace railopt::runner::serve
