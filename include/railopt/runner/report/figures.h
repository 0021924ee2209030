// The figures the design studies share: the cloud of every evaluation on two
// axes (feasible, infeasible, failed apart) with the front and the chosen
// designs over it, and the design variables against the goals.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <railopt/runner/report/page.h>
#include <railopt/runner/report/selection.h>
#include <railopt/runner/report/study_folder.h>
#include <railopt/runner/report/svg/svg_plot.h>

namespace railopt::runner::report {

// Colours with a meaning, the same in every figure: chosen designs take the
// palette in order; the clouds of evaluations are muted.
inline constexpr const char* kFeasibleColor = "#7fa7c9";
inline constexpr const char* kInfeasibleColor = "#E69F00";
inline constexpr const char* kFailedColor = "#C0392B";
inline constexpr const char* kFrontColor = "#0b3c68";
inline constexpr const char* kChosenColor = "#000000";

using ValueOf = std::function<double(const Design&)>;
ValueOf GoalOf(const Goal& g);
ValueOf MetricOf(const std::string& m);
ValueOf InputOf(const std::string& key);

// The design's name, status, inputs and `metrics`, one per line.
std::string DesignTooltip(const Design& d, const std::vector<std::string>& metrics);
// Whether positive values spanning over 1.7 decades want a log axis (a linear
// one hides the low end).
bool WantLog(const std::vector<double>& values);

// One scatter of every evaluation of the folder on (x_of, y_of).
struct Cloud {
  std::string title, x_label, y_label;
  ValueOf x_of, y_of;
  bool x_log = false;                          // the x variable's study scale is log
  const std::vector<Design>* front = nullptr;  // drawn over the cloud when set
  bool connect_front = false;                  // joined by a line (the 2-D front)
  Size size = Size::kSmall;
  std::string caption;
  std::vector<svg::ReferenceLine> references;
  std::optional<std::array<double, 4>> zoom;  // fixed linear x and y ranges
};
// Feasible, infeasible, failed (a rug along the top when only x is known), the
// front and the chosen designs.
void CloudPlot(Page* page, const StudyFolder& f, const Cloud& cloud,
               const std::vector<Chosen>& chosen);

// Above ReportOptions::cloud_cases evaluations, a paragraph saying what the
// clouds draw: the sample of how many cases, the designs kept beside it and the
// front designs drawn individually. Nothing for a cloud of every evaluation.
void CloudStatement(Page* page, const StudyFolder& f, const Selection& selection);

// One small figure per design variable and (label, value) on the y axis,
// under "Design variables against <heading>".
void VariablesSection(Page* page, const StudyFolder& f, const std::vector<Design>* front,
                      const std::vector<Chosen>& chosen,
                      const std::vector<std::pair<std::string, ValueOf>>& ys,
                      const std::string& heading);

}  // namespace railopt::runner::report
