#include "verification_section.h"

#include <algorithm>
#include <cmath>

#include <railopt/runner/design/verify_rules.h>
#include <railopt/runner/report/design_table.h>

// Series are described with designated initializers naming only the fields
// that differ from the defaults (GCC 12 flags every omitted field).
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace railopt::runner::report {
namespace {

// A relative difference as a percentage cell.
std::string DifferenceCell(double search, double verify) {
  return "<td class=\"num\">" + Esc(Fmt(100.0 * RelativeDifference(search, verify), 3)) + " %</td>";
}

// The key metrics either model reports.
std::vector<std::string> ShownMetrics(const StudyFolder& f, const Verification& v) {
  std::vector<std::string> shown;
  for (const auto& m : f.key_metrics) {
    for (const auto& d : v.verified) {
      if (d.search.Find(m) || d.verify.metrics.Find(m)) {
        shown.push_back(m);
        break;
      }
    }
  }
  return shown;
}

double Input(const VerifiedDesign& d, const std::string& key) {
  const auto it = std::find_if(d.inputs.begin(), d.inputs.end(),
                               [&](const auto& input) { return input.first == key; });
  return it != d.inputs.end() ? it->second : kNaN;
}

// The designs that pass: variables, then the search's claim | the time-domain
// figure | their difference for each key metric, and the verified front's mark.
void PassedTable(std::ostream& out, const StudyFolder& f, const Verification& v) {
  const std::vector<std::string> metrics = ShownMetrics(f, v);
  out << "<h3>Designs that pass</h3>\n<div class=\"scroll\"><table><tr><th rowspan=\"2\">design"
         "</th><th rowspan=\"2\">verified front</th>";
  for (const auto& var : f.variables) out << "<th rowspan=\"2\">" << Esc(var.Label()) << "</th>";
  for (const auto& m : metrics) out << "<th colspan=\"3\">" << Esc(MetricLabel(m)) << "</th>";
  out << "<th rowspan=\"2\">contacts per min, counted</th><th rowspan=\"2\">contacts per min, "
         "moments</th></tr>\n<tr>";
  for (size_t i = 0; i < metrics.size(); ++i)
    out << "<th>claim</th><th>time domain</th><th>difference</th>";
  out << "</tr>\n";
  for (const auto& d : v.verified) {
    if (!d.passed) continue;
    out << "<tr><td>" << Esc(d.role) << "</td><td class=\"good\">"
        << (d.on_verified_front ? "&#9679;" : "") << "</td>";
    for (const auto& var : f.variables) out << Cell(Input(d, var.key));
    for (const auto& m : metrics) {
      const double claim = d.Claim(m);
      const double* time = d.time.Find(m);
      out << Cell(claim) << Cell(time ? *time : kNaN) << DifferenceCell(claim, time ? *time : kNaN);
    }
    out << Cell(d.contact_rate_per_min) << Cell(d.contact_rate_estimate_per_min) << "</tr>\n";
  }
  out << "</table></div>\n";
}

// The designs that fail, apart: the rules they fail and why.
void FailedTable(std::ostream& out, const StudyFolder& f, const Verification& v) {
  if (v.passed == static_cast<long>(v.verified.size())) return;
  out << "<h3 id=\"verification-failures\">Designs that fail</h3>\n<div class=\"scroll\"><table>"
         "<tr><th>design</th><th>rules failed</th><th>reason</th>";
  for (const auto& var : f.variables) out << "<th>" << Esc(var.Label()) << "</th>";
  out << "</tr>\n";
  for (const auto& d : v.verified) {
    if (d.passed) continue;
    std::string rules;
    for (const auto& r : d.failures) rules += (rules.empty() ? "" : ", ") + r;
    out << "<tr><td>" << Esc(d.role) << "</td><td class=\"bad\">" << Esc(rules) << "</td><td>"
        << Esc(d.failure_reason) << "</td>";
    for (const auto& var : f.variables) out << Cell(Input(d, var.key));
    out << "</tr>\n";
  }
  out << "</table></div>\n";
}

// Two objectives: each verified design's claim, and its time-domain figures
// marked by the outcome (passes on the front, passes, fails).
void OutcomePlot(Page* page, const Verification& v) {
  if (v.objectives.size() != 2 || v.verified.empty()) return;
  svg::Plot plot(page->FigureOptions("Verified designs", MetricLabel(v.objectives[0]),
                                     MetricLabel(v.objectives[1]), Size::kLarge));
  svg::Series claims{.label = "search's claim",
                     .kind = svg::Series::Kind::kScatter,
                     .color = "#999999",
                     .marker = svg::Marker::kCircle,
                     .filled = false};
  svg::Series front{.label = "verified front (time domain)",
                    .kind = svg::Series::Kind::kScatter,
                    .color = svg::PaletteColor(0),
                    .marker = svg::Marker::kCircle};
  svg::Series passed{.label = "passes, dominated",
                     .kind = svg::Series::Kind::kScatter,
                     .color = svg::PaletteColor(2),
                     .marker = svg::Marker::kDiamond};
  svg::Series failed{.label = "fails (at its time figure, else its claim)",
                     .kind = svg::Series::Kind::kScatter,
                     .color = svg::PaletteColor(1),
                     .marker = svg::Marker::kCross,
                     .marker_size = 4.5};
  for (const auto& d : v.verified) {
    const std::vector<double> figures = ObjectiveFigures(d, v.objectives);
    claims.x.push_back(d.Claim(v.objectives[0]));
    claims.y.push_back(d.Claim(v.objectives[1]));
    claims.tooltips.push_back(d.role + " (claim)");
    svg::Series& s = !d.passed ? failed : d.on_verified_front ? front : passed;
    s.x.push_back(figures[0]);
    s.y.push_back(figures[1]);
    s.tooltips.push_back(d.role + (d.passed ? ": passes" : ": " + d.failure_reason));
  }
  for (auto* s : {&claims, &front, &passed, &failed}) {
    if (!s->x.empty()) plot.Add(*s);
  }
  page->Figure(plot,
               "Each verified design at its search claim (open) and at its time-domain figures: "
               "the verified front, the designs that pass but are dominated, and those that fail "
               "(crosses; the reason on hover and in the table below).");
}

void RefinementTable(std::ostream& out, const Verification& v) {
  if (!v.refined) return;
  const Refinement& r = v.refinement;
  out << "<h3>Refinement</h3>\n<p>" << Esc(r.termination) << " after "
      << (r.rounds.empty() ? 0 : r.rounds.back().round) << " of " << r.max_rounds
      << " rounds (the verified hypervolume settles below 1 % change), " << Esc(Fmt(r.wall_time_s))
      << " s.</p>\n<div class=\"scroll\"><table><tr><th>round</th><th>search evaluations</th>"
         "<th>verify evaluations</th><th>from the record</th><th>designs</th><th>pass</th>"
         "<th>search hypervolume</th><th>verified hypervolume</th><th>change</th>"
         "<th>wall time (s)</th><th>corrected metrics (samples)</th></tr>\n";
  for (const auto& round : r.rounds) {
    std::string surfaces;
    for (const auto& s : round.surfaces)
      surfaces +=
          (surfaces.empty() ? "" : ", ") + s.metric + " (" + std::to_string(s.samples) + ")";
    out << "<tr><td>" << round.round << "</td><td class=\"num\">" << round.search_evaluations
        << "</td><td class=\"num\">" << round.verify_evaluations << "</td><td class=\"num\">"
        << round.verify_replayed << "</td><td class=\"num\">" << round.designs
        << "</td><td class=\"num\">" << round.passed << "</td>" << Cell(round.search_hypervolume)
        << Cell(round.verified_hypervolume) << Cell(100.0 * round.relative_change)
        << Cell(round.wall_time_s) << "<td>" << Esc(surfaces) << "</td></tr>\n";
  }
  out << "</table></div>\n";
}

// Every metric of each design: the search model's, then those only the verify
// model reports.
void AllMetrics(std::ostream& out, const Verification& v) {
  out << "<details><summary>Every metric of each verified design</summary>\n";
  for (const auto& d : v.verified) {
    out << "<h3>" << Esc(d.role) << "</h3>\n<div class=\"scroll\"><table><tr><th>metric</th>"
        << "<th>search (" << Esc(v.search_model) << ")</th><th>verify (" << Esc(v.verify_model)
        << ")</th><th>difference</th><th>time figure</th></tr>\n";
    std::vector<std::string> names;
    for (const auto& [name, value] : d.search.items()) names.push_back(name);
    for (const auto& [name, value] : d.verify.metrics.items()) {
      if (!d.search.Find(name)) names.push_back(name);
    }
    for (const auto& name : names) {
      const double* search = d.search.Find(name);
      const double* verify = d.verify.metrics.Find(name);
      const double* time = d.time.Find(name);
      out << "<tr><td>" << Esc(name) << "</td>" << MetricCell(search) << MetricCell(verify)
          << DifferenceCell(search ? *search : kNaN, verify ? *verify : kNaN) << MetricCell(time)
          << "</tr>\n";
    }
    out << "</table></div>\n";
  }
  out << "</details>\n";
}

// The rules the designs were judged by.
void RulesParagraph(std::ostream& out, const Verification& v) {
  out << "<p>Rules (docs/optimization.md, \"Pass or fail\"): the verify model's run "
      << (v.paired_seeds ? "and its paired ideal reference on the same track seeds " : "")
      << "succeed";
  if (v.duration_min > 0.0)
    out << " over " << Esc(Fmt(v.duration_min)) << " min of track (" << v.realizations
        << " realizations)";
  if (std::isfinite(v.max_contact_rate_per_min))
    out << "; at most " << Esc(Fmt(v.max_contact_rate_per_min)) << " bump-stop contacts per min ("
        << Esc(v.contact_limit_from) << ")";
  std::string ride;
  for (const auto& m : v.ride_metrics) ride += (ride.empty() ? "" : ", ") + m;
  out << "; the time-domain " << Esc(ride) << " at most " << Esc(Fmt(100.0 * v.ride_tolerance, 3))
      << " % above the search's claim. " << v.passed << " of " << v.verified.size()
      << " designs pass";
  if (std::isfinite(v.verified_hypervolume))
    out << "; the verified front's hypervolume (time-domain figures) is "
        << Esc(Fmt(v.verified_hypervolume, 6));
  out << ".</p>\n";
}

}  // namespace

void VerificationSection(Page* page, const StudyFolder& f) {
  if (!f.verification) return;
  const Verification& v = *f.verification;
  std::ostream& out = page->body();
  out << "<h2 id=\"verification\">Verification on " << Esc(v.verify_model) << "</h2>\n"
      << "<p>The designs \"" << Esc(v.designs) << "\" of the search on model "
      << Esc(v.search_model) << ", evaluated after the search on the model study "
      << Esc(v.model_file) << " (model " << Esc(v.verify_model)
      << "). <em>Difference</em> is (time - claim) / |claim|. " << v.verified.size() << " designs; "
      << v.evaluated << " evaluations, " << v.replayed << " from the record, " << v.failed
      << " failed on the verify model.</p>\n";
  RulesParagraph(out, v);
  if (!v.skipped_keys.empty()) {
    std::string keys;
    for (const auto& key : v.skipped_keys) keys += (keys.empty() ? "" : ", ") + key;
    out << "<p class=\"dim\">Not applied to the verify model (it has no such key): " << Esc(keys)
        << ".</p>\n";
  }
  if (!v.note.empty()) out << "<p class=\"warn\">" << Esc(v.note) << "</p>\n";
  RefinementTable(out, v);
  if (v.verified.empty()) return;
  out << "<div class=\"figs\">\n";
  OutcomePlot(page, v);
  out << "</div>\n";
  PassedTable(out, f, v);
  FailedTable(out, f, v);
  AllMetrics(out, v);
}

void VerificationNavLink(std::ostream& html, const StudyFolder& f) {
  if (f.verification) html << "<a href=\"#verification\">verification</a>";
}

}  // namespace railopt::runner::report
