// `railopt cases`: the listings written case by case (case_listing.h) against
// the documents built from all cases at once.
#include <railopt/runner/study/case_listing.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "test_files.h"
#include <railopt/runner/study/listings.h>

namespace railopt::runner {
namespace {

using railopt::testing::TempDir;

// Cases whose columns differ: the second adds an input and a metric, the
// third has an absent metric, a failure with a two-line quoted reason, and
// objectives instead of an objective.
std::vector<RecordedCase> MixedCases() {
  std::vector<RecordedCase> cases(3);
  cases[0].id = 1;
  cases[0].inputs = {{"control.cv", 9000.0}};
  cases[0].metrics.Add("rms_front_accel_g", 0.0365);
  cases[0].objective = 0.0365;
  cases[1].id = 2;
  cases[1].inputs = {{"control.cv", 1.0 / 3.0}, {"control.ca", 400.0}};
  cases[1].metrics.Add("rms_front_accel_g", 0.05);
  cases[1].metrics.Add("avg_power_kw", 2.5);
  cases[1].constraints = {-0.5};
  cases[2].id = 3;
  cases[2].inputs = {{"control.ca", 12.0}};
  cases[2].metrics.AddAbsent("rms_front_accel_g");
  cases[2].status = EvaluationStatus::kNotConverged;
  cases[2].reason = "did not converge, \"gain\" 0.04\nsecond line";
  cases[2].objectives = {1.0, std::numeric_limits<double>::infinity()};
  return cases;
}

std::string StreamedJson(const CaseSource& source) {
  std::ostringstream out;
  WriteCasesJson(source, out);
  return out.str();
}

TEST(CaseListing, JsonWrittenCaseByCaseIsTheWholeDocumentByteForByte) {
  const std::vector<RecordedCase> cases = MixedCases();
  EXPECT_EQ(StreamedJson(CasesOf(cases)), CasesJson(cases).dump(2) + "\n");
  const std::vector<RecordedCase> one(cases.begin(), cases.begin() + 1), none;
  EXPECT_EQ(StreamedJson(CasesOf(one)), CasesJson(one).dump(2) + "\n");
  EXPECT_EQ(StreamedJson(CasesOf(none)), CasesJson(none).dump(2) + "\n");
}

TEST(CaseListing, TheTableHasEveryColumnInOrderOfFirstAppearanceAndAlignedWidths) {
  const std::string text = CasesTable(MixedCases(), false);
  std::istringstream lines(text);
  std::string header, first;
  std::getline(lines, header);
  std::getline(lines, first);
  // The inputs, then the metrics, each where it first appears.
  EXPECT_EQ(header.find("id"), 0u);
  EXPECT_LT(header.find("control.cv"), header.find("control.ca"));
  EXPECT_LT(header.find("control.ca"), header.find("rms_front_accel_g"));
  EXPECT_LT(header.find("rms_front_accel_g"), header.find("avg_power_kw"));
  // Every column starts where its header does: the widest cell sets it.
  EXPECT_EQ(first.find("0.0365"), header.find("rms_front_accel_g"));
  EXPECT_NE(text.find("did not converge, \"gain\" 0.04 second line"), std::string::npos);
  EXPECT_NE(text.find("\n3 cases\n"), std::string::npos);
  const std::string csv = CasesTable(MixedCases(), true);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "id,status,control.cv,control.ca,rms_front_accel_g,avg_power_kw,reason");
}

TEST(CaseListing, AReaderSourceListsWhatItsCasesReadAndABadConditionFailsFirst) {
  TempDir dir;
  {
    auto recorder =
        CaseRecorder::Create(dir.path(), railopt::testing::TestRecorderMetadata(), false);
    for (int i = 0; i < 40; ++i) {
      RecordedCase c;
      c.point = {i / 40.0};
      c.inputs = {{"a.b", i * 0.25}};
      c.metrics.Add("rms_x_in", std::sin(i));
      c.objective = std::sin(i);
      recorder->Record(c);
    }
  }
  const auto reader = CaseReader::Open(dir.path());
  for (const std::string where : {"", "rms_x_in < 0.2", "rms_x_in > 2"}) {
    const std::vector<RecordedCase> all = reader->Cases(where);
    EXPECT_EQ(StreamedJson(CasesOf(*reader, where)), CasesJson(all).dump(2) + "\n") << where;
    std::ostringstream csv;
    WriteCasesTable(CasesOf(*reader, where), true, csv);
    EXPECT_EQ(csv.str(), CasesTable(all, true)) << where;
  }
  std::ostringstream out;
  EXPECT_THROW(WriteCasesTable(CasesOf(*reader, "no_such_column < 1"), true, out), UserError);
  EXPECT_EQ(out.str(), "");  // nothing written before the error
}

}  // namespace
}  // namespace railopt::runner
