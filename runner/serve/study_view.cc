#include "study_view.h"

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <set>

#include <railopt/core/error.h>
#include <railopt/runner/record/folder_lock.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/report/page.h>
#include <railopt/runner/report/report.h>
#include <railopt/runner/report/selection.h>
#include <railopt/runner/report/svg/svg_plot.h>
#include <railopt/runner/serve/study_index.h>
#include <railopt/runner/study/listings.h>

namespace railopt::runner::serve {
namespace {

// Cases read per statement while catching up (a million-case study is read in
// steps, each a bounded allocation).
constexpr std::int64_t kOutcomeChunk = 50000;

// [objectives] reference_point of the recorded study text (empty: none).
std::vector<double> ReferencePoint(const std::string& study_text) {
  std::vector<double> reference;
  try {
    const toml::table root = toml::parse(study_text);
    if (const auto* point = root["objectives"]["reference_point"].as_array()) {
      for (const auto& v : *point) {
        if (const auto number = v.value<double>()) reference.push_back(*number);
      }
    }
  } catch (const toml::parse_error&) {
    // The outline reports a study text that no longer parses.
  }
  return reference;
}

std::string ProgressSvg(const ProgressHistory& progress) {
  const std::string label = progress.ValueLabel();
  svg::PlotOptions o;
  o.title = label.empty() ? "Progress" : label;
  o.x_label = "evaluation";
  o.y_label = label.empty() ? "no objective recorded yet" : label;
  o.width = 560.0;
  o.height = 300.0;
  o.id = "progress";
  o.x_min = 0.0;
  svg::Plot plot(o);
  svg::Series line;
  line.color = "#0b3c68";
  for (const auto& p : progress.Points()) {
    line.x.push_back(p.evaluations);
    line.y.push_back(p.value);
  }
  if (!line.x.empty()) plot.Add(std::move(line));
  return plot.Svg();
}

}  // namespace

void StudyView::Reset() {
  folder_.reset();
  progress_.reset();
  scanned_ = 0;
  progress_svg_at_ = -1;
  stride_ = 1;
  sampled_to_ = 0;
  sample_.clear();
  figures_.clear();
  figures_evaluations_ = 0;
  figures_at_ = {};  // the new study's figures are due at once
}

void StudyView::Refresh(const CaseReader& reader) {
  const std::int64_t last = reader.LastId();
  const std::string status = reader.State("status").value_or("");
  // Fewer cases than read before: the folder holds another study now (--overwrite).
  if (last < scanned_) Reset();
  if (!folder_ || status != folder_status_) {
    // The outline again once the study's status changes: its end brings the
    // result document (the chosen cases, the summary).
    folder_ = report::LoadFolderOutline(directory_, ReportOptions{});
    folder_status_ = status;
  }
  if (!progress_) {
    progress_.emplace(ReferencePoint(folder_->study_text), folder_->constraint_tolerance);
  }
  // Each statement its own short read transaction (autocommit).
  while (scanned_ < last) {
    const std::vector<CaseOutcome> outcomes = reader.Outcomes(scanned_, kOutcomeChunk);
    if (outcomes.empty()) break;
    for (const auto& o : outcomes) progress_->Add(o);
    scanned_ = outcomes.back().id;
  }
}

void StudyView::CatchUpSample(const CaseReader& reader, std::int64_t cap) {
  std::int64_t stride = 1;
  while (stride * cap < scanned_) stride *= 2;
  if (stride < stride_) {  // a larger cap (the study ended): a denser sample
    sample_.clear();
    sampled_to_ = 0;
  } else if (stride > stride_) {
    std::erase_if(sample_, [&](const RecordedCase& c) { return c.id % stride != 0; });
  }
  stride_ = stride;
  std::vector<std::int64_t> ids;
  for (std::int64_t id = (sampled_to_ / stride + 1) * stride; id <= scanned_; id += stride) {
    ids.push_back(id);
  }
  for (auto& c : reader.CasesWithIds(ids)) sample_.push_back(std::move(c));
  sampled_to_ = scanned_;
}

nlohmann::json StudyView::State() {
  const StudyEntry entry = ReadStudyEntry(directory_);
  nlohmann::json state = {{"entry", entry.id}};
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    const auto reader = CaseReader::OpenToRead(directory_);
    Refresh(*reader);
    state["counts"] = {{"evaluations", progress_->evaluations()},
                       {"failed", progress_->failed()},
                       {"infeasible", progress_->infeasible()},
                       {"front", progress_->FrontIds().size()}};
    if (progress_svg_at_ != scanned_) {
      progress_svg_ = ProgressSvg(*progress_);
      progress_svg_at_ = scanned_;
    }
    state["progress"] = {{"label", progress_->ValueLabel()},
                         {"current", progress_->Current()},
                         {"svg", progress_svg_}};
    state["title"] = folder_->title;
    state["kind"] = folder_->kind;
  } catch (const UserError& error) {
    state["error"] = error.what();
  }
  state["figures_version"] = figures_version_;
  return state;
}

std::string StudyView::RenderFigures(const CaseReader& reader) {
  // The sample and every front design (the front is drawn whole), moved into
  // one list for the drawing and back: the sample is held once.
  std::set<std::int64_t> in_sample;
  for (const auto& c : sample_) in_sample.insert(c.id);
  std::vector<std::int64_t> missing;
  for (std::int64_t id : progress_->FrontIds()) {
    if (!in_sample.count(id)) missing.push_back(id);
  }
  std::vector<RecordedCase> cases = std::move(sample_);
  for (auto& c : reader.CasesWithIds(missing)) cases.push_back(std::move(c));
  std::sort(cases.begin(), cases.end(),
            [](const RecordedCase& a, const RecordedCase& b) { return a.id < b.id; });
  const ReportOptions options;
  report::StudyFolder& f = *folder_;
  report::SetEvaluations(&f, &cases, options);
  const report::Selection selection = f.kind_report->Select(f, options);
  report::Page page;
  f.kind_report->WriteSections(&page, f, selection, options);
  f.all.clear();  // the report's copies of the cases
  std::erase_if(cases, [&](const RecordedCase& c) { return c.id % stride_ != 0; });
  sample_ = std::move(cases);
  return page.BodyText();
}

nlohmann::json StudyView::Figures(std::int64_t have) {
  // Before the database, as ReadStudyEntry: a study ending in between is
  // drawn once more, complete.
  const bool live = FolderLockHeld(directory_);
  std::lock_guard<std::mutex> lock(mutex_);
  nlohmann::json out;
  try {
    const auto reader = CaseReader::OpenToRead(directory_);
    Refresh(*reader);
    const auto now = std::chrono::steady_clock::now();
    const double since_s = std::chrono::duration<double>(now - figures_at_).count();
    const bool due =
        !live || since_s >= std::max(kFiguresMinIntervalS, kFiguresCostFactor * render_s_);
    const bool changed = scanned_ != figures_evaluations_ || live != figures_live_;
    if (figures_version_ < 0 || (changed && due)) {
      const auto start = std::chrono::steady_clock::now();
      CatchUpSample(*reader, live ? kLiveCloudCases : kCloudCases);
      figures_ = RenderFigures(*reader);
      figures_at_ = std::chrono::steady_clock::now();
      render_s_ = std::chrono::duration<double>(figures_at_ - start).count();
      figures_evaluations_ = scanned_;
      figures_live_ = live;
      ++figures_version_;
    }
  } catch (const UserError& error) {
    out["error"] = error.what();
    return out;
  }
  out["version"] = figures_version_;
  if (have == figures_version_) return out;
  out["evaluations"] = figures_evaluations_;
  out["html"] = figures_;
  out["sampled"] = stride_ > 1;
  out["stride"] = stride_;
  out["render_s"] = render_s_;
  return out;
}

nlohmann::json StudyView::Cases(const CaseQuery& query) {
  const auto reader = CaseReader::OpenToRead(directory_);
  const CasePage page = reader->Page(query);
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& c : page.cases) rows.push_back(RecordedCaseJson(c));
  return {{"matching", page.matching},
          {"offset", query.offset},
          {"columns", reader->ColumnNames()},
          {"cases", std::move(rows)}};
}

nlohmann::json StudyView::Case(std::int64_t id) {
  const auto reader = CaseReader::OpenToRead(directory_);
  const auto cases = reader->CasesWithIds({id});
  if (cases.empty()) {
    throw UserError(SourceLocation{directory_, 0}, "case", "no case " + std::to_string(id));
  }
  return {{"case", RecordedCaseJson(cases.front())}};
}

}  // namespace railopt::runner::serve
