// Tests of runner/report/svg_* (tick and scale logic, escaping, the SVG it
// draws) and runner/report/ (the HTML report of optimize, sweep, pareto and
// evaluate study folders on the analytic oscillator model).
#include <railopt/runner/report/report.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "test_files.h"
#include <railopt/core/error.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/report/selection.h>
#include <railopt/runner/report/svg/svg_plot.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>

namespace railopt::runner {
namespace {

using railopt::testing::kOscillatorStudy;
using railopt::testing::TempDir;

// ---- svg_plot ----------------------------------------------------------------

TEST(SvgNiceNumber, RoundsToOneTwoTwoAndAHalfFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(svg::NiceNumber(1.2, true), 1.0);
  EXPECT_DOUBLE_EQ(svg::NiceNumber(2.0, true), 2.0);
  EXPECT_DOUBLE_EQ(svg::NiceNumber(3.0, true), 2.5);
  EXPECT_DOUBLE_EQ(svg::NiceNumber(0.37, true), 0.5);
  EXPECT_DOUBLE_EQ(svg::NiceNumber(8.0, true), 10.0);
  EXPECT_DOUBLE_EQ(svg::NiceNumber(3.0, false), 5.0);  // not below x
  EXPECT_DOUBLE_EQ(svg::NiceNumber(1100.0, false), 2000.0);
}

TEST(SvgLinearTicks, UnitRangeHasSixTicksLabelledAtOneDecimal) {
  const auto t = svg::LinearTicks(0.0, 1.0, 6);
  ASSERT_EQ(t.major.size(), 6u);
  const std::vector<std::string> expected = {"0", "0.2", "0.4", "0.6", "0.8", "1.0"};
  EXPECT_EQ(t.labels, expected);
  EXPECT_EQ(t.exponent, 0);
}

TEST(SvgLinearTicks, NegativeRangeHasAZeroTickWithoutSign) {
  const auto t = svg::LinearTicks(-3.7, 12.2, 6);
  const std::vector<std::string> expected = {"-2.5", "0", "2.5", "5.0", "7.5", "10.0", "12.5"};
  // 12.5 > 12.2 is outside: the ticks stay inside the range.
  EXPECT_EQ(t.labels, std::vector<std::string>(expected.begin(), expected.end() - 1));
}

TEST(SvgLinearTicks, TinyNumbersAreMantissasWithTheExponentOnTheAxis) {
  const auto t = svg::LinearTicks(0.0, 2.0e-4, 5);
  EXPECT_EQ(t.exponent, -4);
  ASSERT_FALSE(t.labels.empty());
  EXPECT_EQ(t.labels.back(), "2.0");
}

TEST(SvgLinearTicks, AnyRangeGivesEvenlySpacedNiceTicksInside) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> exponent(-6.0, 6.0), unit(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = std::pow(10.0, exponent(random));
    const double lo = (unit(random) - 0.5) * scale, hi = lo + (0.01 + unit(random)) * scale;
    const auto t = svg::LinearTicks(lo, hi, 6);
    ASSERT_GE(t.major.size(), 3u) << lo << " " << hi;
    ASSERT_LE(t.major.size(), 11u) << lo << " " << hi;
    ASSERT_EQ(t.labels.size(), t.major.size());
    const double step = t.major[1] - t.major[0];
    const double nice = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
    EXPECT_TRUE(std::fabs(nice - 1.0) < 1e-6 || std::fabs(nice - 2.0) < 1e-6 ||
                std::fabs(nice - 2.5) < 1e-6 || std::fabs(nice - 5.0) < 1e-6)
        << "step " << step;
    for (size_t i = 0; i < t.major.size(); ++i) {
      EXPECT_GE(t.major[i], lo - 1e-9 * step);
      EXPECT_LE(t.major[i], hi + 1e-9 * step);
      if (i > 0) {
        EXPECT_NEAR(t.major[i] - t.major[i - 1], step, 1e-6 * step);
      }
    }
    // Distinct labels: the printed resolution matches the step.
    for (size_t i = 1; i < t.labels.size(); ++i) EXPECT_NE(t.labels[i], t.labels[i - 1]);
  }
}

TEST(SvgLogTicks, DecadesWithMinorTicksBetween) {
  const auto t = svg::LogTicks(0.1, 100.0);
  const std::vector<std::string> expected = {"0.1", "1", "10", "100"};
  EXPECT_EQ(t.labels, expected);
  EXPECT_EQ(t.minor.size(), 3u * 8u);  // 2..9 in each of three decades
  EXPECT_DOUBLE_EQ(t.minor.front(), 0.2);
}

TEST(SvgLogTicks, UnderOneDecadeLabelsMoreMantissas) {
  const auto t = svg::LogTicks(0.02, 0.09);
  EXPECT_GE(t.major.size(), 3u);
  EXPECT_EQ(t.labels.front(), "0.02");
  const auto u = svg::LogTicks(0.15, 6.0);  // 1, 2, 5 x 10^k
  const std::vector<std::string> expected = {"0.2", "0.5", "1", "2", "5"};
  EXPECT_EQ(u.labels, expected);
}

TEST(SvgLogTicks, FarFromUnityEveryLabelIsAPowerOfTen) {
  const auto t = svg::LogTicks(1e-9, 1e-3);
  ASSERT_EQ(t.labels.size(), 7u);
  EXPECT_EQ(t.labels.front(), "10⁻⁹");
  EXPECT_EQ(t.labels.back(), "10⁻³");
  // Sixteen decades: every other decade is labelled.
  const auto w = svg::LogTicks(1e-12, 1e4);
  EXPECT_EQ(w.labels.size(), 9u);
}

TEST(SvgAxisRange, LinearRoundsOutToTheNiceStepAndWidensADegenerateRange) {
  const auto [lo, hi] = svg::AxisRange(0.3, 9.7, svg::Scale::kLinear);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_DOUBLE_EQ(hi, 10.0);
  const auto [a, b] = svg::AxisRange(5.0, 5.0, svg::Scale::kLinear);
  EXPECT_LE(a, 4.5);
  EXPECT_GE(b, 5.5);
}

TEST(SvgAxisRange, LogTakesWholeDecadesUnlessThatMoreThanDoublesTheSpan) {
  const auto [lo, hi] = svg::AxisRange(0.013, 0.9, svg::Scale::kLog);
  EXPECT_DOUBLE_EQ(lo, 0.01);
  EXPECT_DOUBLE_EQ(hi, 1.0);
  const auto [a, b] = svg::AxisRange(0.021, 0.029, svg::Scale::kLog);
  EXPECT_GT(a, 0.018);  // not 0.01..0.1
  EXPECT_LT(b, 0.034);
}

TEST(SvgEscape, EscapesTheFiveXmlSpecialCharacters) {
  EXPECT_EQ(svg::EscapeXml("<a href=\"x\">&'</a>"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
  EXPECT_EQ(svg::EscapeXml("plain ²"), "plain ²");
}

TEST(SvgFormatTick, PrintsAtTheResolutionOfTheStep) {
  EXPECT_EQ(svg::FormatTick(0.25, 0.05), "0.25");
  EXPECT_EQ(svg::FormatTick(1500.0, 500.0), "1500");
  EXPECT_EQ(svg::FormatTick(-0.0, 0.1), "0");
}

std::vector<double> Attribute(const std::string& svg, const std::string& element,
                              const std::string& attribute) {
  std::vector<double> values;
  const std::regex pattern("<" + element + " " + attribute + "=\"([-0-9.]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), pattern);
       it != std::sregex_iterator(); ++it) {
    values.push_back(std::stod((*it)[1].str()));
  }
  return values;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(SvgPlot, LogScalePlacesDecadesEvenlyAndDropsNonPositiveValues) {
  svg::PlotOptions o;
  o.title = "t <&>";
  o.x_label = "f (Hz)";
  o.y_label = "y (g)";
  o.x_scale = svg::Scale::kLog;
  o.y_scale = svg::Scale::kLog;
  svg::Plot plot(o);
  svg::Series s;
  s.label = "points";
  s.kind = svg::Series::Kind::kScatter;
  s.x = {1.0, 10.0, 100.0, 0.0, -1.0, 1000.0};
  s.y = {1.0, 10.0, 100.0, 5.0, 5.0, std::nan("")};
  plot.Add(s);
  const std::string out = plot.Svg();
  const auto cx = Attribute(out, "circle", "cx");
  // The legend draws one more circle; the data are the first three.
  ASSERT_EQ(cx.size(), 4u) << "x <= 0 and NaN are not drawn on log axes";
  EXPECT_NEAR(cx[1] - cx[0], cx[2] - cx[1], 0.02);
  EXPECT_GT(cx[1], cx[0]);
  EXPECT_EQ(out.find("t <&>"), std::string::npos);
  EXPECT_NE(out.find("t &lt;&amp;&gt;"), std::string::npos);
  EXPECT_EQ(out.find("nan"), std::string::npos);
  EXPECT_EQ(out.find("inf"), std::string::npos);
  EXPECT_EQ(Count(out, "<g"), Count(out, "</g>"));
  EXPECT_EQ(out.rfind("</svg>"), out.size() - 6);
}

TEST(SvgPlot, LinearScaleIsMonotoneAndYGrowsUpward) {
  svg::PlotOptions o;
  o.x_label = "x";
  o.y_label = "y";
  svg::Plot plot(o);
  svg::Series s;
  s.kind = svg::Series::Kind::kScatter;
  s.x = {0.0, 1.0, 2.0};
  s.y = {0.0, 1.0, 2.0};
  plot.Add(s);
  const std::string out = plot.Svg();
  const auto cx = Attribute(out, "circle", "cx");
  ASSERT_EQ(cx.size(), 3u);  // no label: not in the legend
  EXPECT_NEAR(cx[1] - cx[0], cx[2] - cx[1], 0.02);
  const std::regex cy_pattern("cy=\"([-0-9.]+)\"");
  std::vector<double> cy;
  for (auto it = std::sregex_iterator(out.begin(), out.end(), cy_pattern);
       it != std::sregex_iterator(); ++it) {
    cy.push_back(std::stod((*it)[1].str()));
  }
  ASSERT_EQ(cy.size(), 3u);
  EXPECT_GT(cy[0], cy[1]) << "SVG y runs down; a larger value is drawn higher";
}

TEST(SvgPlot, StepSeriesDrawsOneJoinedPathOverAdjacentBands) {
  svg::PlotOptions o;
  o.x_scale = svg::Scale::kLog;
  o.y_scale = svg::Scale::kLog;
  svg::Plot plot(o);
  svg::Series s;
  s.kind = svg::Series::Kind::kStep;
  s.x = {1.0, 1.259921, 1.587401};  // third-octave centres
  s.y = {0.01, 0.02, 0.015};
  plot.Add(s);
  const std::string out = plot.Svg();
  const std::regex path("<path d=\"(M[^\"]*)\" fill=\"none\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, path));
  EXPECT_EQ(Count(m[1].str(), "M"), 1u) << "adjacent bands share edges";
  EXPECT_EQ(Count(m[1].str(), "H"), 3u);
  EXPECT_EQ(Count(m[1].str(), "V"), 2u);
}

TEST(SvgPlot, EmptyPlotSaysNoData) {
  svg::PlotOptions o;
  o.title = "empty";
  svg::Plot plot(o);
  EXPECT_NE(plot.Svg().find("no data"), std::string::npos);
}

TEST(SvgPlot, IdsComeFromThePageNotFromTheProcess) {
  svg::PlotOptions o;
  svg::Plot plot(o);
  EXPECT_EQ(plot.Svg(), plot.Svg()) << "no counter outlives a call";
  EXPECT_NE(plot.Svg().find("id=\"clip-plot\""), std::string::npos);
  svg::IdCounter page("fig");
  EXPECT_EQ(page.Next(), "fig1");
  EXPECT_EQ(page.Next(), "fig2");
  EXPECT_EQ(svg::IdCounter("fig").Next(), "fig1") << "each page counts from 1";
  o.id = "fig7";
  EXPECT_NE(svg::Plot(o).Svg().find("clip-path=\"url(#clip-fig7)\""), std::string::npos);
}

// ---- selection ---------------------------------------------------------------

// The front of recorded evaluations (a folder without a result document) by
// its definition: the feasible designs with finite goals that no other one
// dominates, designs of equal goals alike, ordered by the first goal as the
// report's own O(N^2) search ordered them.
std::vector<std::int64_t> FrontByDefinition(const report::StudyFolder& f) {
  std::vector<size_t> candidates, front;
  for (size_t i = 0; i < f.all.size(); ++i) {
    bool finite = f.all[i].ok && f.all[i].feasible;
    for (const auto& g : f.goals) finite = finite && std::isfinite(g.Of(f.all[i]));
    if (finite) candidates.push_back(i);
  }
  auto dominates = [&](const report::Design& a, const report::Design& b) {
    bool strictly = false;
    for (const auto& g : f.goals) {
      if (g.Of(a) > g.Of(b)) return false;
      strictly = strictly || g.Of(a) < g.Of(b);
    }
    return strictly;
  };
  for (size_t i : candidates) {
    bool dominated = false;
    for (size_t j : candidates) dominated = dominated || dominates(f.all[j], f.all[i]);
    if (!dominated) front.push_back(i);
  }
  const report::Goal& first = f.goals.front();
  std::sort(front.begin(), front.end(),
            [&](size_t a, size_t b) { return first.Of(f.all[a]) < first.Of(f.all[b]); });
  std::vector<std::int64_t> ids;
  for (size_t i : front) ids.push_back(f.all[i].id);
  return ids;
}

TEST(ReportSelection, FrontOfRecordedEvaluationsKeepsEveryNonDominatedDesignInOrder) {
  std::mt19937 random(7);
  // Few levels per objective: many ties in the first goal and repeated designs.
  std::uniform_int_distribution<int> level(0, 12);
  for (int m : {2, 3, 4}) {
    report::StudyFolder f;
    for (int k = 0; k < m; ++k) {
      std::string goal = "f";  // appended, as the names below (GCC 12's -Wrestrict)
      goal += std::to_string(k);
      f.goals.push_back({goal, "f", k});
    }
    for (int i = 0; i < 600; ++i) {
      report::Design d;
      d.id = i + 1;
      d.name = "#";  // appended: `"#" + ...` trips GCC 12's -Wrestrict false positive
      d.name += std::to_string(d.id);
      for (int k = 0; k < m; ++k) d.objectives.push_back(level(random));
      d.ok = i % 17 != 0;
      d.feasible = d.ok && i % 11 != 0;
      if (i % 23 == 0) d.objectives[1] = std::nan("");
      f.all.push_back(d);
    }
    std::vector<std::int64_t> ids;
    for (const auto& d : report::FrontDesigns(f)) ids.push_back(d.id);
    const auto expected = FrontByDefinition(f);
    ASSERT_GE(expected.size(), 3u) << m << " objectives";
    EXPECT_EQ(ids, expected) << m << " objectives";
  }
}

// ---- report ------------------------------------------------------------------

// A study file with characters that must be escaped in the report's <pre>.
const std::string kOptimizeStudy = railopt::testing::OscillatorOptimize(
    "# optimize <damping> & \"ratio\" for the report test\n", -2000.0, 3, 300);

const char* kSweepStudy = R"([study]
kind = "sweep"
model = "osc.toml"
[[variables]]
key = "oscillator.damping"
lower = 50.0
upper = 800.0
levels = 4
scale = "log"
[[variables]]
key = "oscillator.stiffness"
lower = 1000.0
upper = 4000.0
levels = 5
[sweep]
method = "grid"
)";

const std::string kParetoStudy =
    railopt::testing::OscillatorPareto("nsga2", "reference_point = [10.0, 2.0]\n", "");

struct RanStudy {
  std::string out_dir;
  StudyResult result;
};

RanStudy RunInFolder(const TempDir& dir, const std::string& name, const std::string& text) {
  dir.Write("osc.toml", kOscillatorStudy);
  const std::string path = dir.Write(name + ".toml", text);
  RunOptions options;
  options.threads = 2;
  options.out_dir = dir.path() + "/" + name + "-out";
  options.show_progress = false;
  RanStudy ran{options.out_dir, RunStudy(path, options)};
  WriteOutputs(ran.result, options.out_dir, "railopt run " + path);
  return ran;
}

std::string ReadFile(const std::string& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// What every report must satisfy: a full page, self-contained, no script, every
// figure a closed SVG, no unprintable numbers.
void ExpectSelfContainedPage(const std::string& html) {
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("url(http"), std::string::npos);
  // The only URL is the SVG namespace name (an identifier, never fetched).
  const size_t urls = Count(html, "http://") + Count(html, "https://");
  EXPECT_EQ(urls, Count(html, "xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_EQ(Count(html, "<svg"), Count(html, "</svg>"));
  EXPECT_EQ(html.find(">nan<"), std::string::npos);
  EXPECT_EQ(html.find("\"nan\""), std::string::npos);
  EXPECT_EQ(html.find("\"inf\""), std::string::npos);
}

TEST(Report, OptimizeStudyShowsStatisticsSearchVariablesBestDesignAndStudyFile) {
  TempDir dir;
  const auto ran = RunInFolder(dir, "opt", kOptimizeStudy);
  WriteReport(ran.out_dir, ReportOptions{});
  const std::string html = ReadFile(ran.out_dir + "/report.html");
  ExpectSelfContainedPage(html);
  const auto reader = CaseReader::Open(ran.out_dir);
  const auto count = reader->Count();
  ASSERT_GT(count, 10);
  EXPECT_NE(html.find("<th>evaluations recorded</th><td>" + std::to_string(count) + "</td>"),
            std::string::npos);
  size_t failed = 0;
  for (const auto& c : reader->Cases()) failed += c.status == EvaluationStatus::kOk ? 0 : 1;
  ASSERT_GT(failed, 0u) << "c <= 0 is unstable: the study has failed points";
  EXPECT_NE(html.find("<th>failed evaluations</th><td>" + std::to_string(failed) + "</td>"),
            std::string::npos);
  EXPECT_NE(html.find("failed (no metrics)"), std::string::npos) << "failed points are drawn";
  EXPECT_NE(html.find("Objective during the search"), std::string::npos);
  EXPECT_NE(html.find("rms velocity vs damping ratio"), std::string::npos)
      << "objective metric against the constrained metric";
  EXPECT_NE(html.find("oscillator.damping (lb-s/in)"), std::string::npos) << "variable with unit";
  EXPECT_NE(html.find("rms velocity (in/s)"), std::string::npos) << "metric with unit";
  // The best design's damping, c* = 0.2 * 2 sqrt(k m) = 200 lb-s/in, in its table row.
  const auto json = ToJson(ran.result);
  const double best = json["cases"][0]["inputs"]["oscillator.damping"].template get<double>();
  EXPECT_NEAR(best, 200.0, 0.5);
  char cell[64];
  std::snprintf(cell, sizeof cell, "<td class=\"num\">%.4g</td>", best);
  EXPECT_NE(html.find(cell), std::string::npos);
  // The study file, escaped.
  EXPECT_NE(html.find("# optimize &lt;damping&gt; &amp; &quot;ratio&quot; for the report test"),
            std::string::npos);
  EXPECT_EQ(html.find("<damping>"), std::string::npos);
  EXPECT_GE(Count(html, "<svg"), 5u);
}

TEST(Report, SweepStudyRanksDesignsByTheHeadlineMetricAndPlotsEveryVariable) {
  TempDir dir;
  const auto ran = RunInFolder(dir, "sweep", kSweepStudy);
  const std::string html = ReportHtml(ran.out_dir, ReportOptions{});
  ExpectSelfContainedPage(html);
  EXPECT_NE(html.find("<th>evaluations recorded</th><td>20</td>"), std::string::npos);
  EXPECT_NE(html.find("Best designs by rms displacement (in)"), std::string::npos);
  EXPECT_NE(html.find("rms displacement vs oscillator.damping"), std::string::npos);
  EXPECT_NE(html.find("rms displacement vs oscillator.stiffness"), std::string::npos);
  // The lowest rms displacement of the grid: the stiffest, most damped corner.
  const size_t table = html.find("Best designs by");
  const size_t first_row = html.find("<tr><td>", table);
  ASSERT_NE(first_row, std::string::npos);
  const std::string row = html.substr(first_row, html.find("</tr>", first_row) - first_row);
  EXPECT_NE(row.find(">800<"), std::string::npos) << row;
  EXPECT_NE(row.find(">4000<"), std::string::npos) << row;
}

TEST(Report, ParetoStudyDrawsTheFrontWithExtremesAndKneeMarked) {
  TempDir dir;
  const auto ran = RunInFolder(dir, "front", kParetoStudy);
  const std::string html = ReportHtml(ran.out_dir, ReportOptions{});
  ExpectSelfContainedPage(html);
  EXPECT_NE(html.find("Pareto front"), std::string::npos);
  EXPECT_NE(html.find("min rms displacement"), std::string::npos);
  EXPECT_NE(html.find("min natural frequency"), std::string::npos);
  EXPECT_NE(html.find(">knee<"), std::string::npos);
  EXPECT_NE(html.find("<th>hypervolume</th>"), std::string::npos);
  const auto json = ToJson(ran.result);
  size_t front = 0;
  for (const auto& c : json["cases"]) front += c["name"].get<std::string>().rfind("front", 0) == 0;
  ASSERT_GE(front, 3u);
  EXPECT_NE(html.find("<p>" + std::to_string(front) + " non-dominated feasible designs"),
            std::string::npos);
}

// The ids of a page's figures, in page order.
std::vector<std::string> ClipIds(const std::string& html) {
  static const std::regex pattern("<clipPath id=\"([^\"]+)\"");
  std::vector<std::string> ids;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), pattern);
       it != std::sregex_iterator(); ++it) {
    ids.push_back((*it)[1].str());
  }
  return ids;
}

TEST(Report, TwoReportsInOneProcessHaveTheSameSvgIds) {
  TempDir dir;
  const auto front = RunInFolder(dir, "front", kParetoStudy);
  const auto sweep = RunInFolder(dir, "sweep", kSweepStudy);
  const std::string first = ReportHtml(front.out_dir, ReportOptions{});
  const std::string other = ReportHtml(sweep.out_dir, ReportOptions{});
  const std::string again = ReportHtml(front.out_dir, ReportOptions{});
  const auto ids = ClipIds(first);
  ASSERT_GE(ids.size(), 3u);
  EXPECT_EQ(ids.front(), "clip-fig1");
  EXPECT_EQ(ClipIds(again), ids);
  EXPECT_EQ(again, first) << "no state carried from one report to the next";
  ASSERT_FALSE(ClipIds(other).empty());
  EXPECT_EQ(ClipIds(other).front(), "clip-fig1") << "every page counts its figures from 1";
  const std::set<std::string> unique(ids.begin(), ids.end());
  EXPECT_EQ(unique.size(), ids.size()) << "ids are unique within a page";
}

TEST(Report, EvaluateFolderWithoutDatabaseListsTheMetrics) {
  TempDir dir;
  const std::string path = dir.Write("osc.toml", kOscillatorStudy);
  RunOptions options;
  options.record_tables = true;
  const auto result = RunStudy(path, options);
  WriteOutputs(result, dir.path() + "/out", "railopt run osc.toml");
  ReportOptions report;
  report.study_path = path;
  const std::string html = ReportHtml(dir.path() + "/out", report);
  ExpectSelfContainedPage(html);
  EXPECT_NE(html.find("<code>natural_frequency_hz</code>"), std::string::npos);
  EXPECT_NE(html.find("[oscillator]"), std::string::npos) << "the study file given";
}

TEST(Report, FolderWithoutAStudyIsAUserError) {
  TempDir dir;
  EXPECT_THROW(ReportHtml(dir.path(), ReportOptions{}), UserError);
  EXPECT_THROW(ReportHtml(dir.path() + "/missing", ReportOptions{}), UserError);
  dir.Write("notes.json", R"({"hello": 1})");  // a JSON that is no result document
  EXPECT_THROW(ReportHtml(dir.path(), ReportOptions{}), UserError);
}

TEST(Report, CorruptCaseDatabaseIsAUserErrorNotACrash) {
  TempDir dir;
  dir.Write("cases.sqlite", std::string(4096, 'x'));
  EXPECT_THROW(ReportHtml(dir.path(), ReportOptions{}), UserError);
}

TEST(Report, InvalidOptionsAreRejected) {
  ReportOptions options;
  options.table_rows = 0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_FALSE(error.empty());
  TempDir dir;
  const auto ran = RunInFolder(dir, "sweep", kSweepStudy);
  EXPECT_THROW(ReportHtml(ran.out_dir, options), UserError);
}

}  // namespace
}  // namespace railopt::runner
