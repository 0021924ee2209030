// The report of a large study (runner/report/evaluation_stream.cc): above
// ReportOptions::cloud_cases evaluations its clouds draw a fixed-size sample,
// so that the page's size does not grow with the case count, while the front,
// the counts and the chosen designs stay those of every case.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "test_files.h"
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/report/report.h>
#include <railopt/runner/report/svg/svg_plot.h>

namespace railopt::runner {
namespace {

// A pareto study folder of `cases` synthetic evaluations of the oscillator
// study (no result document: the report searches the recorded front). Its
// front is known: `front` designs on the line f0 + f1 = 1 (f0 = j / (front -
// 1)), every other ok design above f0 + f1 = 1.1 in the unit square, so that a
// front design with f0 in [1 - f1, f0] (an interval longer than the front's
// spacing) dominates it. Every 97th evaluation off the front failed.
struct SyntheticFront {
  std::string folder;
  std::vector<std::int64_t> front_ids;
  std::int64_t failed = 0;
};

SyntheticFront WriteSyntheticFront(const railopt::testing::TempDir& dir, const std::string& name,
                                   std::int64_t cases, std::int64_t front) {
  dir.Write("osc.toml", railopt::testing::kOscillatorStudy);
  const std::string text = railopt::testing::OscillatorPareto("nsga2", "", "");
  RecorderMetadata meta;
  meta.study_path = dir.Write(name + ".toml", text);
  meta.study_text = text;
  meta.study_hash = ContentHash(text);
  meta.kind = "pareto";
  meta.code_version = "test";
  SyntheticFront out{dir.path() + "/" + name, {}, 0};
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::int64_t spacing = cases / front;
  auto recorder = CaseRecorder::Create(out.folder, meta, false);
  std::vector<RecordedCase> batch;
  for (std::int64_t i = 1; i <= cases; ++i) {
    RecordedCase& c = batch.emplace_back();
    const double u = unit(random), v = unit(random);
    c.point = {u, v};
    c.inputs = {{"oscillator.stiffness", 500.0 + 7500.0 * u},
                {"oscillator.damping", 50.0 + 350.0 * v}};
    double f0 = unit(random), f1 = unit(random);
    while (f0 + f1 <= 1.1) f0 = unit(random), f1 = unit(random);
    const bool on_front =
        i % spacing == 7 && static_cast<std::int64_t>(out.front_ids.size()) < front;
    if (on_front) {
      f0 = static_cast<double>(out.front_ids.size()) / static_cast<double>(front - 1);
      f1 = 1.0 - f0;
      out.front_ids.push_back(i);  // ids are the evaluation order, from 1
    }
    if (i % 97 == 0 && !on_front) {
      c.status = EvaluationStatus::kUnstable;
      c.reason = "synthetic: unstable";
      ++out.failed;
    } else {
      c.metrics.Add("rms_displacement_in", f0);
      c.metrics.Add("natural_frequency_hz", f1);
      c.metrics.Add("damping_ratio", 0.1);
      c.objectives = {f0, f1};
      c.constraints = {0.1 - 0.3};
    }
    if (batch.size() == 4096 || i == cases) {
      recorder->RecordBatch(batch);
      batch.clear();
    }
  }
  recorder->SetState("status", "complete");
  recorder->Flush();
  return out;
}

size_t Occurrences(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

ReportOptions WithoutModel(int cloud_cases) {
  ReportOptions options;
  options.evaluate_designs = false;  // the synthetic designs' metrics are not the model's
  options.cloud_cases = cloud_cases;
  return options;
}

// The sampled page holds every front design (its tooltip, in the front's
// series), the counts of every case and the statement of what was drawn.
void ExpectWholeFrontAndStatement(const std::string& html, const SyntheticFront& s,
                                  std::int64_t cases, int sample) {
  EXPECT_NE(html.find("<th>evaluations recorded</th><td>" + std::to_string(cases) + "</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<th>failed evaluations</th><td>" + std::to_string(s.failed) + "</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<p>" + std::to_string(s.front_ids.size()) + " non-dominated feasible"),
            std::string::npos);
  EXPECT_NE(html.find("a deterministic sample of " + std::to_string(sample) + " of " +
                      std::to_string(cases) + " cases"),
            std::string::npos);
  EXPECT_NE(
      html.find("the " + std::to_string(s.front_ids.size()) + " front designs drawn individually"),
      std::string::npos);
  for (std::int64_t id : s.front_ids) {
    EXPECT_GE(Occurrences(html, "<title>#" + std::to_string(id) + "\n"), 1u) << "front #" << id;
  }
}

TEST(ReportScale, PageSizeDoesNotGrowWithTheCaseCountAndKeepsTheWholeFront) {
  railopt::testing::TempDir dir;
  constexpr int kSample = 2000;
  const SyntheticFront small = WriteSyntheticFront(dir, "small", 20000, 40);
  const SyntheticFront large = WriteSyntheticFront(dir, "large", 200000, 40);
  const std::string small_html = ReportHtml(small.folder, WithoutModel(kSample));
  const std::string large_html = ReportHtml(large.folder, WithoutModel(kSample));
  ExpectWholeFrontAndStatement(small_html, small, 20000, kSample);
  ExpectWholeFrontAndStatement(large_html, large, 200000, kSample);
  // Ten times the cases, the same sample size: the pages differ by the kept
  // designs (the front, each key metric's lowest) and the numbers' digits. A
  // cloud of every case would make the large page ten times the small one.
  const double ratio =
      static_cast<double>(large_html.size()) / static_cast<double>(small_html.size());
  EXPECT_LT(ratio, 1.1) << small_html.size() << " and " << large_html.size() << " bytes";
  EXPECT_GT(ratio, 0.9) << small_html.size() << " and " << large_html.size() << " bytes";
  // Deterministic: the same database, the same page.
  EXPECT_EQ(ReportHtml(large.folder, WithoutModel(kSample)), large_html);
}

TEST(ReportScale, SampledPageFindsTheFrontTheFullCloudFinds) {
  railopt::testing::TempDir dir;
  const SyntheticFront s = WriteSyntheticFront(dir, "front", 12000, 25);
  const std::string full = ReportHtml(s.folder, WithoutModel(20000));
  const std::string sampled = ReportHtml(s.folder, WithoutModel(1000));
  EXPECT_EQ(full.find("id=\"drawn\""), std::string::npos) << "every case drawn: no statement";
  ExpectWholeFrontAndStatement(sampled, s, 12000, 1000);
  // The table of front designs and the chosen designs (extremes, knee) are
  // the same, read from the two pages.
  auto section = [](const std::string& html, const std::string& from, const std::string& to) {
    const size_t a = html.find(from), b = html.find(to, a);
    return a == std::string::npos || b == std::string::npos ? std::string() : html.substr(a, b - a);
  };
  const std::string table = section(full, "<h2 id=\"best\">", "</table>");
  ASSERT_FALSE(table.empty());
  EXPECT_EQ(section(sampled, "<h2 id=\"best\">", "</table>"), table);
  const std::string chosen = section(full, "<h2 id=\"chosen\">", "<h2 id=\"study\">");
  ASSERT_FALSE(chosen.empty());
  EXPECT_EQ(section(sampled, "<h2 id=\"chosen\">", "<h2 id=\"study\">"), chosen);
}

TEST(ReportScale, CloudCasesBelowOneIsRejected) {
  railopt::testing::TempDir dir;
  const SyntheticFront s = WriteSyntheticFront(dir, "tiny", 200, 4);
  EXPECT_THROW(ReportHtml(s.folder, WithoutModel(0)), UserError);
}

// A scatter of `n` points on distinct pixels (a grid over the frame), open
// triangles, with or without a tooltip each.
std::string ScatterSvg(int n, bool tooltips) {
  svg::Series s;
  s.kind = svg::Series::Kind::kScatter;
  s.marker = svg::Marker::kTriangle;
  s.filled = false;
  s.color = "#E69F00";
  for (int i = 0; i < n; ++i) {
    s.x.push_back(i % 80);
    s.y.push_back(i / 80);
    // Appended: `"#" + ...` trips GCC 12's -Wrestrict false positive.
    std::string tooltip = "#";
    tooltip += std::to_string(i + 1);
    if (tooltips) s.tooltips.push_back(tooltip);
  }
  svg::PlotOptions o;
  o.x_label = "x";
  o.y_label = "y";
  svg::Plot plot(o);
  plot.Add(s);
  return plot.Svg();
}

TEST(ReportScale, ALargeCloudWithoutTooltipsIsOnePathOfItsMarkers) {
  // 4 800 markers (over the 3 000 that merge them), each its own pixel.
  const std::string merged = ScatterSvg(4800, false);
  const std::string each = ScatterSvg(4800, true);
  const std::string small = ScatterSvg(2400, false);
  // A single marker: the frame's paths (axes, grid) and the marker's.
  const size_t one = Occurrences(ScatterSvg(1, false), "<path");
  EXPECT_LE(Occurrences(merged, "<path"), one) << "one path for the markers";
  EXPECT_GE(Occurrences(each, "<path"), 4800u) << "a marker with a tooltip is an element";
  EXPECT_GE(Occurrences(small, "<path"), 2400u) << "a small series is drawn as before";
  // The merged path holds every marker: one closed triangle each.
  const size_t triangles = Occurrences(merged, "Z");
  EXPECT_GE(triangles, 4800u);
}

}  // namespace
}  // namespace railopt::runner
