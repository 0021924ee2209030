// The report page: its body as the sections write it, the ids of its figures,
// and the HTML document around it (head and style, title, navigation,
// warnings, run statistics, the study file, footer).
#pragma once

#include <ostream>
#include <sstream>
#include <string>

#include <railopt/runner/report/study_folder.h>
#include <railopt/runner/report/svg/svg_plot.h>

namespace railopt::runner::report {

// Two figure sizes keep the page regular: wide (two per row at 1400 px) and
// small (three per row); large is the 2-D Pareto front, the page's main figure.
enum class Size { kSmall, kWide, kLarge };

class Page {
 public:
  std::ostream& body() { return body_; }
  std::string BodyText() const { return body_.str(); }
  // Options of the next figure, with its id in this page.
  svg::PlotOptions FigureOptions(const std::string& title, const std::string& x_label,
                                 const std::string& y_label, Size size);
  // The plot and its caption as a <figure>.
  void Figure(const svg::Plot& plot, const std::string& caption);

 private:
  std::ostringstream body_;
  svg::IdCounter ids_{"fig"};
};

// The page's CSS (style.cc).
extern const char* const kStyle;

// The run statistics table: evaluations, failures, wall time, the summary's
// termination and the recorded run's metadata.
void RunStatistics(std::ostream& out, const StudyFolder& f);

// The whole HTML document with `page` as the kind's and chosen designs'
// sections.
std::string PageHtml(const StudyFolder& f, const Page& page);

}  // namespace railopt::runner::report
