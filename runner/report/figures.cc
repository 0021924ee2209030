#include "plot_aliases.h"
#include <railopt/runner/report/figures.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace railopt::runner::report {
namespace {

// Studies with more evaluations draw their cloud without per-point tooltips.
constexpr size_t kMaxCloudTooltips = 3000;

// The evaluations of the cloud, by what became of them.
struct CloudSeries {
  Series feasible, infeasible, failed;
  size_t failed_without_x = 0;
};

CloudSeries EvaluationSeries(const StudyFolder& f, const Cloud& cloud) {
  CloudSeries c{.feasible = {.label = f.kind_report->feasible_label(),
                             .kind = Series::Kind::kScatter,
                             .color = kFeasibleColor,
                             .marker_size = 2.6,
                             .opacity = 0.75},
                .infeasible = {.label = "infeasible",
                               .kind = Series::Kind::kScatter,
                               .color = kInfeasibleColor,
                               .marker = Marker::kTriangle,
                               .marker_size = 2.8,
                               .filled = false},
                .failed = {.label = "failed (no metrics)",
                           .kind = Series::Kind::kRugTop,
                           .color = kFailedColor,
                           .line_width = 1.2}};
  for (const auto& d : f.all) {
    const double x = cloud.x_of(d), y = cloud.y_of(d);
    // A metric the design's configuration does not compute: no point, and no
    // failure either.
    if (d.ok && Metrics::IsAbsent(y)) continue;
    if (!d.ok || !std::isfinite(y)) {
      if (std::isfinite(x)) {
        c.failed.x.push_back(x);
      } else {
        ++c.failed_without_x;
      }
      continue;
    }
    Series& s = d.feasible ? c.feasible : c.infeasible;
    s.x.push_back(x);
    s.y.push_back(y);
    // Tooltips on every point of a large cloud would make the page tens of MB;
    // the front and the chosen designs keep theirs.
    s.tooltips.push_back(f.all.size() <= kMaxCloudTooltips ? DesignTooltip(d, f.key_metrics) : "");
  }
  return c;
}

PlotOptions CloudOptions(Page* page, const Cloud& cloud, const CloudSeries& c) {
  std::vector<double> ys = c.feasible.y, xs = c.feasible.x;
  ys.insert(ys.end(), c.infeasible.y.begin(), c.infeasible.y.end());
  xs.insert(xs.end(), c.infeasible.x.begin(), c.infeasible.x.end());
  PlotOptions o = page->FigureOptions(cloud.title, cloud.x_label, cloud.y_label, cloud.size);
  // A log design variable is shown on its scale; a metric spanning decades
  // (flow, power) on a log axis, else the low end of a front is a smudge.
  o.x_scale = cloud.x_log || WantLog(xs) ? Scale::kLog : Scale::kLinear;
  o.y_scale = WantLog(ys) ? Scale::kLog : Scale::kLinear;
  if (cloud.zoom) {
    const auto& zoom = *cloud.zoom;
    o.x_scale = o.y_scale = Scale::kLinear;
    o.x_min = zoom[0], o.x_max = zoom[1], o.y_min = zoom[2], o.y_max = zoom[3];
  }
  if (c.failed_without_x > 0) {
    o.note =
        std::to_string(c.failed_without_x) + " failed evaluations have no value on either axis";
  }
  return o;
}

Series FrontSeries(const StudyFolder& f, const Cloud& cloud) {
  Series s{.label = "Pareto front",
           .kind = cloud.connect_front ? Series::Kind::kLine : Series::Kind::kScatter,
           .color = kFrontColor,
           .line_width = 1.6,
           .marker = Marker::kCircle,
           .marker_size = 3.4};
  std::vector<std::pair<double, const Design*>> sorted;
  for (const auto& d : *cloud.front) sorted.emplace_back(cloud.x_of(d), &d);
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [x, d] : sorted) {
    s.x.push_back(x);
    s.y.push_back(cloud.y_of(*d));
    s.tooltips.push_back(DesignTooltip(*d, f.key_metrics));
  }
  return s;
}

void AddChosen(Plot* plot, const StudyFolder& f, const Cloud& cloud,
               const std::vector<Chosen>& chosen) {
  Series s{.label = "chosen designs",
           .kind = Series::Kind::kScatter,
           .color = kChosenColor,
           .marker = Marker::kDiamond,
           .marker_size = 4.2};
  for (size_t i = 0; i < chosen.size(); ++i) {
    const double x = cloud.x_of(chosen[i].design), y = cloud.y_of(chosen[i].design);
    s.x.push_back(x);
    s.y.push_back(y);
    s.tooltips.push_back(chosen[i].role + "\n" + DesignTooltip(chosen[i].design, f.key_metrics));
    plot->Annotate({x, y, chosen[i].role, kChosenColor});
  }
  plot->Add(std::move(s));
}

}  // namespace

ValueOf GoalOf(const Goal& g) {
  return [g](const Design& d) { return g.Of(d); };
}
ValueOf MetricOf(const std::string& m) {
  return [m](const Design& d) { return d.Metric(m); };
}
ValueOf InputOf(const std::string& key) {
  return [key](const Design& d) { return d.Input(key); };
}

std::string DesignTooltip(const Design& d, const std::vector<std::string>& metrics) {
  std::ostringstream t;
  t << d.name;
  if (!d.ok)
    t << " (" << d.status << ")";
  else if (!d.feasible)
    t << " (infeasible)";
  for (const auto& [k, v] : d.inputs) t << "\n" << k << " = " << Fmt(v, 5);
  for (const auto& m : metrics) {
    const double v = d.Metric(m);
    if (std::isfinite(v)) {
      t << "\n" << m << " = " << Fmt(v, 5);
    } else if (d.ok && d.metrics.Find(m) != nullptr) {
      t << "\n" << m << " = n/a";  // absent: not computed by the design's configuration
    }
  }
  return t.str();
}

bool WantLog(const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    if (v <= 0.0) return false;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return hi > 0.0 && hi / lo > 50.0;
}

void CloudPlot(Page* page, const StudyFolder& f, const Cloud& cloud,
               const std::vector<Chosen>& chosen) {
  CloudSeries c = EvaluationSeries(f, cloud);
  Plot plot(CloudOptions(page, cloud, c));
  if (!c.feasible.x.empty()) plot.Add(std::move(c.feasible));
  if (!c.infeasible.x.empty()) plot.Add(std::move(c.infeasible));
  if (!c.failed.x.empty()) plot.Add(std::move(c.failed));
  if (cloud.front && !cloud.front->empty()) plot.Add(FrontSeries(f, cloud));
  if (!chosen.empty()) AddChosen(&plot, f, cloud, chosen);
  for (const auto& r : cloud.references) plot.AddReference(r);
  page->Figure(plot, cloud.caption);
}

void CloudStatement(Page* page, const StudyFolder& f, const Selection& selection) {
  if (!f.cloud.sampled) return;
  const size_t kept = f.all.size() - f.cloud.sample;
  std::ostream& out = page->body();
  out << "<p class=\"dim\" id=\"drawn\">Drawn in the clouds of evaluations: a deterministic "
         "sample of "
      << f.cloud.sample << " of " << f.tally.evaluations
      << " cases (the ids of lowest hash, the same sample at every report of this database) and "
      << kept << " designs kept beside it from every case (the lowest by each key metric";
  if (f.cloud.improvements > 0) {
    out << ", the " << f.cloud.improvements << " evaluations that lowered the best objective";
  }
  out << (f.cloud.front_searched ? ", the non-dominated designs)" : ")");
  const size_t front = selection.front.size();
  if (front > 0) {
    out << "; the " << front << (front == 1 ? " front design" : " front designs")
        << " drawn individually";
  }
  out << ". The counts, the front, the tables and the chosen designs are of every case.</p>\n";
}

void VariablesSection(Page* page, const StudyFolder& f, const std::vector<Design>* front,
                      const std::vector<Chosen>& chosen,
                      const std::vector<std::pair<std::string, ValueOf>>& ys,
                      const std::string& heading) {
  if (f.variables.empty() || ys.empty()) return;
  std::ostream& out = page->body();
  out << "<h2 id=\"variables\">Design variables against " << heading
      << "</h2>\n<div class=\"figs\">\n";
  for (const auto& v : f.variables) {
    for (const auto& [label, y_of] : ys) {
      CloudPlot(page, f,
                {.title = WithoutUnit(label) + " vs " + v.key,
                 .x_label = v.Label(),
                 .y_label = label,
                 .x_of = InputOf(v.key),
                 .y_of = y_of,
                 .x_log = v.log,
                 .front = front},
                chosen);
    }
  }
  out << "</div>\n";
}

}  // namespace railopt::runner::report
