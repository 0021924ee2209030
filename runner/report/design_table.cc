#include <railopt/runner/report/design_table.h>

namespace railopt::runner::report {

std::string Cell(double v) { return "<td class=\"num\">" + Esc(Fmt(v, 4)) + "</td>"; }

std::string MetricCell(const double* value) {
  if (value != nullptr && Metrics::IsAbsent(*value)) return "<td class=\"num\">n/a</td>";
  return Cell(value ? *value : kNaN);
}

std::string MetricCell(const Design& d, const std::string& metric) {
  return d.ok ? MetricCell(d.metrics.Find(metric)) : Cell(kNaN);
}

void DesignTable(Page* page, const StudyFolder& f, const std::vector<Design>& rows,
                 const std::vector<std::string>& roles) {
  const bool objective = f.kind_report->objective_column();
  std::ostream& out = page->body();
  out << "<div class=\"scroll\"><table><tr><th>design</th>";
  if (!roles.empty()) out << "<th>role</th>";
  out << "<th>status</th>";
  for (const auto& v : f.variables) out << "<th>" << Esc(v.Label()) << "</th>";
  if (objective) out << "<th>objective</th>";
  for (const auto& m : f.key_metrics) out << "<th>" << Esc(MetricLabel(m)) << "</th>";
  out << "</tr>\n";
  for (size_t r = 0; r < rows.size(); ++r) {
    const Design& d = rows[r];
    // A case of the result document shows its database id too. (Appending
    // rather than `"#" + ...` keeps GCC 12's -Wrestrict false positive away.)
    std::string hash_id(1, '#');
    hash_id += std::to_string(d.id);
    out << "<tr><td>" << Esc(d.name);
    if (d.id && d.name != hash_id) out << " <span class=\"dim\">" << hash_id << "</span>";
    out << "</td>";
    if (!roles.empty()) out << "<td>" << Esc(r < roles.size() ? roles[r] : "") << "</td>";
    std::string status = d.ok ? (d.feasible ? "feasible" : "infeasible") : d.status;
    out << "<td class=\"" << (d.ok && d.feasible ? "good" : "bad") << "\""
        << (d.reason.empty() ? "" : " title=\"" + Esc(d.reason) + "\"") << ">" << Esc(status)
        << "</td>";
    for (const auto& v : f.variables) out << Cell(d.Input(v.key));
    if (objective) out << Cell(d.objective);
    for (const auto& m : f.key_metrics) out << MetricCell(d, m);
    out << "</tr>\n";
  }
  out << "</table></div>\n";
}

void BestTable(Page* page, const StudyFolder& f, const std::string& heading,
               const std::string& note, const std::vector<Design>& rows) {
  std::ostream& out = page->body();
  out << "<h2 id=\"best\">" << Esc(heading) << "</h2>\n";
  if (!note.empty()) out << "<p class=\"dim\">" << Esc(note) << "</p>\n";
  DesignTable(page, f, rows, {});
}

}  // namespace railopt::runner::report
