// `railopt cases DIR --csv`: RFC 4180 fields and numbers that read back exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/case_listing.h>

namespace railopt::runner {
namespace {

// An RFC 4180 reader, written from the RFC (not from the writer): quoted
// fields may hold commas, newlines and doubled quotes.
std::vector<std::vector<std::string>> ReadCsv(const std::string& text) {
  std::vector<std::vector<std::string>> records(1);
  std::string field;
  bool quoted = false, was_quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"' && field.empty() && !was_quoted) {
      quoted = was_quoted = true;
    } else if (c == ',' || c == '\n') {
      records.back().push_back(field);
      field.clear();
      was_quoted = false;
      if (c == '\n') records.emplace_back();
    } else {
      field += c;
    }
  }
  if (records.back().empty()) records.pop_back();
  return records;
}

TEST(CasesCsv, NumbersRoundTripAndTextIsQuotedAsRfc4180Says) {
  const std::vector<double> values = {
      0.1, 1.0 / 3.0, 5e-324, 1.7976931348623157e308, 123456.78901234567, -2.5e-7};
  std::vector<RecordedCase> cases;
  for (size_t i = 0; i < values.size(); ++i) {
    RecordedCase c;
    c.id = static_cast<std::int64_t>(i + 1);
    c.inputs = {{"control.cv", values[i] * 3.0}};
    c.metrics.Add("rms_front_accel_g", values[i]);
    cases.push_back(c);
  }
  cases.back().status = EvaluationStatus::kInfeasibleDesign;
  cases.back().reason = "supply 90 psig, below \"exhaust\", 100 psig\nsecond line";
  const auto records = ReadCsv(CasesTable(cases, true));
  ASSERT_EQ(records.size(), cases.size() + 1);
  EXPECT_EQ(records[0], (std::vector<std::string>{"id", "status", "control.cv", "rms_front_accel_g",
                                                  "reason"}));
  for (size_t i = 0; i < values.size(); ++i) {
    const auto& r = records[i + 1];
    ASSERT_EQ(r.size(), 5u) << i;
    EXPECT_EQ(std::strtod(r[2].c_str(), nullptr), values[i] * 3.0) << r[2];
    EXPECT_EQ(std::strtod(r[3].c_str(), nullptr), values[i]) << r[3];
  }
  EXPECT_EQ(records.back()[1], "infeasible-design");
  EXPECT_EQ(records.back()[4], cases.back().reason) << "the reason is kept, commas and all";
}

}  // namespace
}  // namespace railopt::runner
