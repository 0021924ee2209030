// The script of the dashboard's pages (page_html.h): plain JavaScript, no
// library. It polls the dashboard's API every 3 s and fills the page in with
// DOM nodes (text through textContent; only the figures, SVG the server drew,
// go in as HTML). A study's page polls only its status (a few numbers) and
// draws its progress, figures and cases again only when the evaluations
// moved, and while the study runs at most every REFRESH_MS: a page left open
// takes little from the study it watches.
#include "page_html.h"

namespace railopt::runner::serve {

const char* const kDashboardScript = R"JS(
(function () {
  "use strict";
  var R = window.RAILOPT, POLL_MS = 3000, REFRESH_MS = 15000;
  function $(id) { return document.getElementById(id); }
  function el(tag, text, cls) {
    var e = document.createElement(tag);
    if (text !== undefined && text !== null) e.textContent = text;
    if (cls) e.className = cls;
    return e;
  }
  function num(v, digits) {
    if (v === null || v === undefined || !isFinite(v)) return "\u2013";
    var a = Math.abs(v);
    if (a !== 0 && (a >= 1e6 || a < 1e-3)) return v.toExponential(3);
    return String(+v.toPrecision(digits || 4));
  }
  // A recorded metric: null is one the case's configuration does not compute.
  function metric(v, digits) { return v === null ? "n/a" : num(v, digits); }
  function duration(s) {
    if (s === null || s === undefined || !isFinite(s)) return "\u2013";
    s = Math.max(0, Math.round(s));
    var h = Math.floor(s / 3600), m = Math.floor((s % 3600) / 60);
    return (h ? h + " h " : "") + (h || m ? m + " min " : "") + (s % 60) + " s";
  }
  function get(url) {
    return fetch(url, {cache: "no-store", credentials: "same-origin"}).then(function (r) {
      return r.json().then(function (body) {
        if (!r.ok) throw new Error(body.error || r.statusText);
        return body;
      });
    });
  }
  function later(fn) { setTimeout(fn, POLL_MS); }
  function row(table, cells, tag) {
    var tr = el("tr");
    cells.forEach(function (c) { tr.appendChild(el(tag || "td", c)); });
    table.appendChild(tr);
    return tr;
  }

  // The index: one row per study folder; an error or a note on its own row.
  function index() {
    get("/api/studies").then(function (doc) {
      var body = $("studies").tBodies[0];
      body.textContent = "";
      doc.studies.forEach(function (s) {
        var tr = row(body, ["", s.kind, s.status, s.is_study ? String(s.evaluations) : "",
                            num(s.evaluations_per_s, 3), duration(s.elapsed_s),
                            duration(s.eta_s), s.directory]);
        tr.className = "study status-" + s.status.replace(/ /g, "-");
        if (s.is_study && !s.error) {
          var a = el("a", s.name);
          a.href = "/study/" + s.id;
          tr.cells[0].appendChild(a);
        } else {
          tr.cells[0].textContent = s.name;
        }
        if (s.error || s.note) {
          var note = row(body, [s.error || s.note]);
          note.className = s.error ? "error" : "note";
          note.cells[0].colSpan = 8;
        }
      });
      $("updated").textContent = new Date().toLocaleTimeString();
    }).catch(function (e) {
      $("updated").textContent = "(not updated: " + e.message + ")";
    }).then(function () { later(index); });
  }

  // A study's page.
  var shown = {evaluations: -1, status: "", at: 0, figures: -1, counts: null};
  var query = {where: "", order: "id", desc: 1, offset: 0, limit: 50};
  var api = "/api/study/" + R.id;

  function facts(e, counts) {
    var t = $("facts");
    t.textContent = "";
    var recorded = e.recorded_status && e.recorded_status !== e.status ?
        " (recorded: " + e.recorded_status + ")" : "";
    [["status", e.status + recorded], ["kind", e.kind],
     ["evaluations", e.evaluations + (e.expected_evaluations ? " of " + e.expected_evaluations : "")],
     ["failed / infeasible", counts ? counts.failed + " / " + counts.infeasible : "\u2013"],
     ["evaluations per second", num(e.evaluations_per_s, 3)],
     ["elapsed", duration(e.elapsed_s)], ["ETA", duration(e.eta_s)], ["folder", e.directory]
    ].forEach(function (r) {
      var tr = el("tr");
      tr.appendChild(el("th", r[0]));
      tr.appendChild(el("td", r[1]));
      t.appendChild(tr);
    });
    var done = e.expected_evaluations ? Math.min(100, 100 * e.evaluations / e.expected_evaluations) : 0;
    $("bar").style.width = done + "%";
  }

  function reportLink(e) {
    var p = $("report-link");
    p.textContent = "";
    if (e.has_report) {
      var a = el("a", "The static report (report.html)");
      a.href = "/study/" + R.id + "/report.html";
      p.appendChild(a);
    } else {
      p.textContent = "No static report yet: `railopt report " + e.directory + "` writes it.";
    }
  }

  // Every POLL_MS: the status; the rest when the evaluations or the status
  // moved, while running at most every REFRESH_MS.
  function poll() {
    get(api + "/status").then(function (e) {
      facts(e, shown.counts);
      reportLink(e);
      $("error").textContent = e.error || "";
      var moved = e.evaluations !== shown.evaluations || e.status !== shown.status;
      var due = e.status !== "running" || Date.now() - shown.at >= REFRESH_MS;
      if (!moved || !due) return;
      shown.evaluations = e.evaluations;
      shown.status = e.status;
      shown.at = Date.now();
      return study();
    }).catch(function (err) {
      $("error").textContent = "not updated: " + err.message;
    }).then(function () { later(poll); });
  }

  function study() {
    return get(api).then(function (doc) {
      var e = doc.entry;
      $("title").textContent = doc.title || e.name;
      document.title = e.name + " \u2013 railopt";
      shown.counts = doc.counts;
      facts(e, doc.counts);
      $("error").textContent = doc.error || e.error || "";
      if (doc.progress) {
        $("progress").innerHTML = doc.progress.svg;
        $("progress-heading").textContent = "Progress" +
            (doc.progress.label ? ": " + doc.progress.label + " " + num(doc.progress.current, 5) : "");
      }
      cases();
      figures();
    });
  }

  function figures() {
    get(api + "/figures" + (shown.figures >= 0 ? "?have=" + shown.figures : "")).then(function (doc) {
      if (doc.html === undefined) return;
      shown.figures = doc.version;
      $("figures").innerHTML = doc.html;
      $("figures-note").textContent = "As of " + doc.evaluations + " evaluations" +
          (doc.sampled ? "; the clouds show every " + doc.stride + "th evaluation and the whole front" : "") +
          ". While the study runs they are drawn again every 30 s or more, with at most " +
          "5000 evaluations in the clouds.";
    }).catch(function (err) { $("figures-note").textContent = err.message; });
  }

  function cases() {
    var q = "?where=" + encodeURIComponent(query.where) + "&order=" + encodeURIComponent(query.order) +
        "&desc=" + query.desc + "&offset=" + query.offset + "&limit=" + query.limit;
    get(api + "/cases" + q).then(function (doc) {
      $("where-error").textContent = "";
      drawCases(doc);
    }).catch(function (err) { $("where-error").textContent = err.message; });
  }

  function sortBy(name) {
    query.desc = query.order === name ? 1 - query.desc : 0;
    query.order = name;
    query.offset = 0;
    cases();
  }

  function drawCases(doc) {
    var t = $("case-table"), first = doc.cases[0];
    t.textContent = "";
    query.matching = doc.matching;
    var to = Math.min(doc.matching, query.offset + doc.cases.length);
    $("range").textContent = (doc.cases.length ? (query.offset + 1) + "\u2013" + to : "none") +
        " of " + doc.matching + " cases";
    if (!first) return;
    var names = ["id", "status"].concat(Object.keys(first.inputs), Object.keys(first.metrics));
    var head = row(t, names, "th");
    Array.prototype.forEach.call(head.cells, function (th, i) {
      th.className = "sort";
      if (names[i] === query.order) th.textContent += query.desc ? " \u25BE" : " \u25B4";
      th.onclick = function () { sortBy(names[i]); };
    });
    doc.cases.forEach(function (c) {
      var values = [String(c.id), c.status];
      names.slice(2).forEach(function (n) {
        values.push(n in c.inputs ? num(c.inputs[n], 5) : metric(c.metrics[n], 5));
      });
      var tr = row(t, values);
      tr.className = "case";
      tr.onclick = function () { showCase(c.id); };
    });
  }

  function showCase(id) {
    get(api + "/case/" + id).then(function (doc) {
      var c = doc["case"], box = $("case");
      box.textContent = "";
      $("case-heading").textContent = "Case " + c.id + " (" + c.status + ")";
      if (c.reason) box.appendChild(el("p", c.reason, "warn"));
      [["inputs", c.inputs], ["metrics", c.metrics]].forEach(function (part) {
        box.appendChild(el("h3", part[0]));
        var t = el("table", null, "list");
        var shown = part[0] === "metrics" ? metric : num;
        Object.keys(part[1]).forEach(function (k) { row(t, [k, shown(part[1][k], 6)]); });
        box.appendChild(t);
      });
      box.appendChild(el("p", "wall time " + num(c.wall_time_s, 3) + " s, thread " + c.thread, "ro"));
    }).catch(function (err) { $("case").textContent = err.message; });
  }

  if (R.page === "index") {
    index();
  } else {
    $("filter").onsubmit = function (ev) {
      ev.preventDefault();
      query.where = $("where").value;
      query.offset = 0;
      cases();
    };
    $("prev").onclick = function () { query.offset = Math.max(0, query.offset - query.limit); cases(); };
    $("next").onclick = function () {
      if (query.offset + query.limit < query.matching) query.offset += query.limit;
      cases();
    };
    poll();
  }
})();
)JS";

}  // namespace railopt::runner::serve
