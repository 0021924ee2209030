#include <railopt/runner/report/verification_section.h>

#include <algorithm>

#include <railopt/runner/report/design_table.h>

namespace railopt::runner::report {
namespace {

// A relative difference as a percentage cell.
std::string DifferenceCell(double search, double verify) {
  return "<td class=\"num\">" + Esc(Fmt(100.0 * RelativeDifference(search, verify), 3)) + " %</td>";
}

// The verify model's outcome of a design: ok, its failure with the reason, or
// not evaluated (the study stopped first).
std::string StatusCell(const VerifiedDesign& d) {
  if (d.verify.ok()) return "<td class=\"good\">ok</td>";
  const std::string status = d.evaluated ? ToString(d.verify.status) : "not evaluated";
  return "<td class=\"bad\">" + Esc(status) + ": " + Esc(d.verify.reason) + "</td>";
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

// One row per design: variables, then search | verify | difference of each
// key metric, then the verify model's status.
void SummaryTable(std::ostream& out, const StudyFolder& f, const Verification& v) {
  const std::vector<std::string> metrics = ShownMetrics(f, v);
  out << "<div class=\"scroll\"><table><tr><th rowspan=\"2\">design</th>";
  for (const auto& var : f.variables) out << "<th rowspan=\"2\">" << Esc(var.Label()) << "</th>";
  for (const auto& m : metrics) out << "<th colspan=\"3\">" << Esc(MetricLabel(m)) << "</th>";
  out << "<th rowspan=\"2\">verify model</th></tr>\n<tr>";
  for (size_t i = 0; i < metrics.size(); ++i)
    out << "<th>search</th><th>verify</th><th>difference</th>";
  out << "</tr>\n";
  for (const auto& d : v.verified) {
    out << "<tr><td>" << Esc(d.role) << "</td>";
    for (const auto& var : f.variables) {
      const auto it = std::find_if(d.inputs.begin(), d.inputs.end(),
                                   [&](const auto& input) { return input.first == var.key; });
      out << Cell(it != d.inputs.end() ? it->second : kNaN);
    }
    for (const auto& m : metrics) {
      const double* search = d.search.Find(m);
      const double* verify = d.verify.metrics.Find(m);
      out << Cell(search ? *search : kNaN) << Cell(verify ? *verify : kNaN)
          << DifferenceCell(search ? *search : kNaN, verify ? *verify : kNaN);
    }
    out << StatusCell(d) << "</tr>\n";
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
        << ")</th><th>difference</th></tr>\n";
    std::vector<std::string> names;
    for (const auto& [name, value] : d.search.items()) names.push_back(name);
    for (const auto& [name, value] : d.verify.metrics.items()) {
      if (!d.search.Find(name)) names.push_back(name);
    }
    for (const auto& name : names) {
      const double* search = d.search.Find(name);
      const double* verify = d.verify.metrics.Find(name);
      out << "<tr><td>" << Esc(name) << "</td>" << Cell(search ? *search : kNaN)
          << Cell(verify ? *verify : kNaN)
          << DifferenceCell(search ? *search : kNaN, verify ? *verify : kNaN) << "</tr>\n";
    }
    out << "</table></div>\n";
  }
  out << "</details>\n";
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
      << "). <em>Difference</em> is (verify - search) / |search|. " << v.verified.size()
      << " designs; " << v.evaluated << " evaluated, " << v.replayed << " from the record, "
      << v.failed << " failed on the verify model.</p>\n";
  if (!v.skipped_keys.empty()) {
    std::string keys;
    for (const auto& key : v.skipped_keys) keys += (keys.empty() ? "" : ", ") + key;
    out << "<p class=\"dim\">Not applied to the verify model (it has no such key): " << Esc(keys)
        << ".</p>\n";
  }
  if (!v.note.empty()) out << "<p class=\"warn\">" << Esc(v.note) << "</p>\n";
  if (v.verified.empty()) return;
  SummaryTable(out, f, v);
  AllMetrics(out, v);
}

void VerificationNavLink(std::ostream& html, const StudyFolder& f) {
  if (f.verification) html << "<a href=\"#verification\">verification</a>";
}

}  // namespace railopt::runner::report
