#include "page_html.h"

#include <railopt/runner/report/page.h>

namespace railopt::runner::serve {
namespace {

// The dashboard's own rules, beside the report's (report/style.cc).
const char* const kDashboardStyle = R"(
.ro { color: #555; font-size: 13px; margin: 2px 0 10px; }
table.list td, table.list th { padding: 3px 8px; border-bottom: 1px solid #e2e6ea; text-align: left; }
table.list th.sort { cursor: pointer; text-decoration: underline dotted; }
table.list tbody tr.case:hover { background: #eef4fa; cursor: pointer; }
tr.error td { color: #C0392B; } tr.note td { color: #666; font-style: italic; }
.bar { width: 420px; height: 10px; background: #e2e6ea; border-radius: 3px; margin: 6px 0; }
.bar div { height: 10px; background: #0072B2; border-radius: 3px; width: 0; }
.scroll { overflow-x: auto; max-width: 100%; }
#where { font-family: monospace; }
.warn:empty { display: none; }
)";

std::string Head(const std::string& title) {
  return std::string("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">") +
         "<meta name=\"viewport\" content=\"width=device-width\"><title>" + title +
         "</title><style>" + report::kStyle + kDashboardStyle + "</style></head>\n<body>\n";
}

const char* const kReadOnly =
    "<p class=\"ro\">Read-only: this dashboard reads the study folders and never writes to "
    "them; it neither starts nor stops a study. It updates itself every 3 s.</p>\n";

std::string Tail(const std::string& page, const std::string& id) {
  return "<script>window.RAILOPT = {page: \"" + page + "\", id: \"" + id + "\"};</script>\n" +
         "<script>" + kDashboardScript + "</script>\n</body></html>\n";
}

}  // namespace

std::string IndexPageHtml() {
  return Head("railopt studies") + "<h1>railopt studies</h1>\n" + kReadOnly +
         "<table class=\"list\" id=\"studies\"><thead><tr><th>study</th><th>kind</th>"
         "<th>status</th><th>evaluations</th><th>evaluations/s</th><th>elapsed</th>"
         "<th>ETA</th><th>folder</th></tr></thead><tbody></tbody></table>\n"
         "<p class=\"ro\">Updated <span id=\"updated\">never</span>.</p>\n" +
         Tail("index", "");
}

std::string StudyPageHtml(const std::string& id) {
  return Head("railopt study") +
         "<p><a href=\"/\">&larr; all studies</a></p>\n<h1 id=\"title\">study</h1>\n" + kReadOnly +
         "<p id=\"error\" class=\"warn\"></p>\n"
         "<table class=\"list\" id=\"facts\"></table>\n<div class=\"bar\"><div id=\"bar\"></div>"
         "</div>\n<p id=\"report-link\"></p>\n"
         "<h2 id=\"progress-heading\">Progress</h2>\n<div id=\"progress\"></div>\n"
         "<h2>Figures</h2>\n<p class=\"ro\" id=\"figures-note\"></p>\n"
         "<div id=\"figures\"><p>Reading the evaluations&hellip;</p></div>\n"
         "<h2 id=\"cases\">Cases</h2>\n<form id=\"filter\"><input id=\"where\" size=\"70\" "
         "placeholder=\"a --where condition: status = 'ok' AND rms_front_accel_g &lt; 0.05\"> "
         "<button type=\"submit\">Filter</button></form>\n"
         "<p id=\"where-error\" class=\"warn\"></p>\n"
         "<p><button id=\"prev\" type=\"button\">&lsaquo; previous</button> <span id=\"range\">"
         "</span> <button id=\"next\" type=\"button\">next &rsaquo;</button></p>\n"
         "<div class=\"scroll\"><table class=\"list\" id=\"case-table\"></table></div>\n"
         "<h2 id=\"case-heading\">Case</h2>\n<div id=\"case\"><p class=\"ro\">Click a row of the "
         "table for the case's inputs and metrics.</p></div>\n" +
         Tail("study", id);
}

}  // namespace railopt::runner::serve
