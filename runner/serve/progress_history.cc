#include "progress_history.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <railopt/optim/pareto.h>

namespace railopt::runner::serve {
namespace {

// a dominates or equals b (every objective minimized).
bool DominatesOrEquals(const std::vector<double>& a, const std::vector<double>& b) {
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] > b[i]) return false;
  }
  return true;
}

bool AllFinite(const std::vector<double>& values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

void ProgressHistory::AddToFront(const std::vector<double>& objectives, std::int64_t id) {
  for (const auto& [member, member_id] : front_) {
    if (member.size() == objectives.size() && DominatesOrEquals(member, objectives)) return;
  }
  std::erase_if(front_, [&](const auto& member) {
    return member.first.size() == objectives.size() && DominatesOrEquals(objectives, member.first);
  });
  front_.emplace_back(objectives, id);
  front_changed_ = true;
}

void ProgressHistory::Add(const CaseOutcome& o) {
  ++evaluations_;
  const bool ok = o.status == EvaluationStatus::kOk;
  bool feasible = ok;
  for (double g : o.constraints) feasible = feasible && g <= tolerance_;
  for (double h : o.equalities) feasible = feasible && std::fabs(h) <= tolerance_;
  if (!ok) ++failed_;
  if (ok && !feasible) ++infeasible_;
  if (feasible && o.objectives.size() >= 2 && AllFinite(o.objectives)) {
    multi_ = true;
    AddToFront(o.objectives, o.id);
  } else if (feasible && o.objectives.empty() && std::isfinite(o.objective)) {
    best_ = single_ ? std::min(best_, o.objective) : o.objective;
    single_ = true;
  }
  if (evaluations_ >= next_checkpoint_) {
    if (multi_ || single_) points_.push_back({static_cast<double>(evaluations_), Value()});
    next_checkpoint_ = evaluations_ + std::max<std::int64_t>(1, evaluations_ / 50);
  }
}

double ProgressHistory::Value() const {
  if (!multi_) return best_;
  if (!front_changed_) return front_value_;
  front_changed_ = false;
  if (!HasHypervolume()) {
    front_value_ = static_cast<double>(front_.size());
  } else {
    std::vector<std::vector<double>> points;
    for (const auto& member : front_) points.push_back(member.first);
    front_value_ = optim::Hypervolume(points, reference_);
  }
  return front_value_;
}

std::vector<ProgressHistory::Point> ProgressHistory::Points() const {
  std::vector<Point> points = points_;
  if ((multi_ || single_) &&
      (points.empty() || points.back().evaluations < static_cast<double>(evaluations_))) {
    points.push_back({static_cast<double>(evaluations_), Value()});
  }
  return points;
}

std::string ProgressHistory::ValueLabel() const {
  if (single_) return "best feasible objective";
  if (!multi_) return "";
  return HasHypervolume() ? "front hypervolume" : "designs on the front";
}

double ProgressHistory::Current() const {
  return multi_ || single_ ? Value() : std::numeric_limits<double>::quiet_NaN();
}

// optim::Hypervolume is exact in 1 to 3 objectives.
bool ProgressHistory::HasHypervolume() const {
  return !front_.empty() && !reference_.empty() &&
         reference_.size() == front_.front().first.size() && reference_.size() <= 3;
}

std::vector<std::int64_t> ProgressHistory::FrontIds() const {
  std::vector<std::int64_t> ids;
  for (const auto& member : front_) ids.push_back(member.second);
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace railopt::runner::serve
