// The `profile` study kind (runner/kinds/profile/profile_study.h): metrics at the stated
// amplitude, the conicity-against-amplitude table and its report figure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "test_files.h"
#include <railopt/runner/report/report.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>

namespace railopt::runner {
namespace {

using railopt::testing::TempDir;

// Radii linear in the tread with conicity 0.025 and a flange root beyond 0.46 in
// (slope x 10); contact angles linear with Delta_1 = 0.12 for a = 28.2 in.
std::string ProfileCsv() {
  std::string text =
      "wheelset_displacement_in,rolling_radius_left_in,rolling_radius_right_in,"
      "contact_angle_left_rad,contact_angle_right_rad\n";
  for (int i = -30; i <= 30; ++i) {
    const double y = 0.02 * i;
    auto kink = [](double u) { return u > 0.46 ? 10.0 * (u - 0.46) : 0.0; };
    char line[200];
    std::snprintf(line, sizeof(line), "%.4f,%.9f,%.9f,%.9f,%.9f\n", y, 18.0 + 0.025 * (y + kink(y)),
                  18.0 - 0.025 * (y - kink(-y)), 0.025 + 0.12 / 28.2 * y, 0.025 - 0.12 / 28.2 * y);
    text += line;
  }
  return text;
}

TEST(ProfileStudy, ConicityAtTheStatedAmplitudeAndAgainstAmplitude) {
  TempDir dir;
  dir.Write("wheelset.csv", ProfileCsv());
  const std::string path = dir.Write("p.toml",
                                     "[study]\nkind = \"profile\"\n[[data]]\nfile = "
                                     "\"wheelset.csv\"\nname = \"amcoach\"\n[profile]\n"
                                     "amplitude_in = 0.3\n");
  RunOptions options;
  options.show_progress = false;
  const StudyResult result = RunStudy(path, options);
  ASSERT_EQ(result.kind_name(), "profile");
  ASSERT_EQ(result.cases.size(), 1u);
  const Metrics& m = result.cases[0].evaluation.metrics;
  EXPECT_NEAR(m.Get("conicity"), 0.025, 1e-7);
  EXPECT_NEAR(m.Get("contact_angle_constant"), 0.12, 1e-7);
  EXPECT_EQ(m.Get("conicity_points"), 31.0);  // -0.30 .. +0.30 in 0.02 in steps
  const Table& t = result.cases[0].evaluation.tables.front();
  ASSERT_EQ(t.name, "linearization");
  // Every amplitude from 0.02 in (3 points: slope and offset) to 0.6 in.
  ASSERT_EQ(t.rows(), 30u);
  EXPECT_NEAR(t.data[0].front(), 0.02, 1e-12);
  for (size_t r = 0; r < t.rows(); ++r) {
    if (t.data[0][r] <= 0.46) {
      EXPECT_NEAR(t.data[1][r], 0.025, 1e-7) << t.data[0][r];
    }
  }
  EXPECT_GT(t.data[1].back(), 0.03);  // the flange root raises it beyond the tread

  const std::string out = dir.path() + "/out";
  WriteOutputs(result, out, "railopt run p.toml");
  WriteReport(out, ReportOptions{});
  const std::string html = railopt::testing::ReadText(out + "/report.html");
  EXPECT_NE(html.find("amcoach: effective conicity"), std::string::npos);
  EXPECT_NE(html.find("amcoach: contact-angle constant"), std::string::npos);
}

TEST(ProfileStudy, AnAmplitudeWithTooFewPointsNamesTheKey) {
  TempDir dir;
  dir.Write("wheelset.csv", ProfileCsv());
  const std::string path =
      dir.Write("p.toml",
                "[study]\nkind = \"profile\"\n[[data]]\nfile = \"wheelset.csv\"\n[profile]\n"
                "amplitude_in = 0.01\n");
  RunOptions options;
  options.show_progress = false;
  try {
    RunStudy(path, options);
    ADD_FAILURE() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("profile.amplitude_in"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("wheelset.csv"), std::string::npos) << e.what();
  }
}

// [[data]] with `rail`: the file is the wheel's shape and the contact table is
// computed (signal/contact_geometry.h): a cone of conicity 0.04 on a crowned rail.
TEST(ProfileStudy, WheelAndRailShapesGiveTheirConicity) {
  TempDir dir;
  std::string wheel = "lateral_in,radius_in\n", rail = "lateral_in,height_in\n";
  char line[100];
  for (int i = -2000; i <= 2000; ++i) {
    const double s = 0.001 * i;
    std::snprintf(line, sizeof(line), "%.4f,%.12f\n", s, 18.0 - 0.04 * s);
    wheel += line;
    if (i >= -1000 && i <= 1000) {
      std::snprintf(line, sizeof(line), "%.4f,%.12f\n", s, -s * s / 20.0);
      rail += line;
    }
  }
  dir.Write("wheel.csv", wheel);
  dir.Write("rail.csv", rail);
  const std::string path = dir.Write("p.toml",
                                     "[study]\nkind = \"profile\"\n[[data]]\nfile = "
                                     "\"wheel.csv\"\nrail = \"rail.csv\"\n[profile]\n"
                                     "shift_max_in = 0.4\nshift_step_in = 0.02\n");
  RunOptions options;
  options.show_progress = false;
  const StudyResult result = RunStudy(path, options);
  ASSERT_EQ(result.cases.size(), 1u);
  const Metrics& m = result.cases[0].evaluation.metrics;
  EXPECT_NEAR(m.Get("conicity"), 0.04, 1e-9);
  EXPECT_NEAR(m.Get("contact_angle_constant"), 0.0, 1e-9);
  // A missing rail file is bad input naming the key.
  const std::string bad = dir.Write("q.toml",
                                    "[study]\nkind = \"profile\"\n[[data]]\nfile = "
                                    "\"wheel.csv\"\nrail = \"none.csv\"\n");
  try {
    (void)RunStudy(bad, options);
    FAIL() << "expected a UserError";
  } catch (const UserError& e) {
    EXPECT_EQ(e.key(), "data[0].rail") << e.what();
  }
}

}  // namespace
}  // namespace railopt::runner
