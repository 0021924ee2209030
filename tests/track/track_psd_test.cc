#include <railopt/track/track_psd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include <railopt/core/error.h>

namespace railopt::track {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(TrackPsdTest, Class6IsTheThesisSet) {
  const AnalyticTrackParameters p = FraClass(6);
  // Section 3.4a: A = 0.00159 in^2-rad/ft, Omega_c = 2 pi/25, Omega_s = 0.1335 rad/ft.
  EXPECT_DOUBLE_EQ(p.roughness_alignment * 12.0, 0.00159);
  EXPECT_DOUBLE_EQ(p.roughness_crosslevel * 12.0, 0.00159);
  EXPECT_DOUBLE_EQ(p.break_wavenumber_c * 12.0, 2.0 * kPi / 25.0);
  EXPECT_DOUBLE_EQ(p.break_wavenumber_s * 12.0, 0.1335);
}

TEST(TrackPsdTest, MetricTableClass6AgreesWithThesisWithinRounding) {
  // The metric FRA table (classes 1-5 come from it) must give the thesis'
  // class 6 back through our conversion. The published metric A = 0.0339 is
  // 0.73 % above 0.00159 in^2-rad/ft (a rounded conversion in the literature),
  // so the tolerance is 1 %; a wrong conversion factor (12, 2.54, 0.3048) is off
  // by far more.
  const double a_metric = 0.0339 / 6.4516 * 0.0254;  // cm^2-rad/m -> in^2-rad/in
  EXPECT_NEAR(a_metric * 12.0 / 0.00159, 1.0, 0.01);
  EXPECT_NEAR(0.4380 * 0.3048 / 0.1335, 1.0, 0.005);
  EXPECT_NEAR(0.8245 * 0.3048 / (2 * kPi / 25), 1.0, 0.005);
}

TEST(TrackPsdTest, RoughnessDecreasesWithClass) {
  for (int c = 1; c < 6; ++c) {
    const double omega = 2 * kPi / (50.0 * 12.0);  // 50 ft wavelength
    EXPECT_GT(AlignmentPsd(FraClass(c), omega), AlignmentPsd(FraClass(c + 1), omega)) << c;
    EXPECT_GT(CrosslevelPsd(FraClass(c), omega), CrosslevelPsd(FraClass(c + 1), omega)) << c;
  }
  EXPECT_THROW(FraClass(0), UserError);
  EXPECT_THROW(FraClass(7), UserError);
}

TEST(TrackPsdTest, ClosedFormsOfEquations346And347) {
  const AnalyticTrackParameters p = FraClass(6);
  const double o = 0.05 / 12.0, oc = p.break_wavenumber_c, os = p.break_wavenumber_s;
  EXPECT_DOUBLE_EQ(AlignmentPsd(p, o),
                   p.roughness_alignment * oc * oc / (o * o * (o * o + oc * oc)));
  EXPECT_DOUBLE_EQ(CrosslevelPsd(p, o),
                   4 * p.roughness_crosslevel * oc * oc / ((o * o + oc * oc) * (o * o + os * os)));
  // Units: in^2/(rad/in) is 12 x in^2/(rad/ft).
  const double s_ft = 0.00159 * (2 * kPi / 25) * (2 * kPi / 25) /
                      (0.05 * 0.05 * (0.05 * 0.05 + (2 * kPi / 25) * (2 * kPi / 25)));
  EXPECT_NEAR(AlignmentPsd(p, o) / 12.0 / s_ft, 1.0, 1e-12);
}

TEST(TrackPsdTest, TemporalConversionPreservesMeanSquare) {
  // integral S(Omega) dOmega over [O1, O2] == integral S_f(f) df over the
  // matching band at any speed (1e-6: fine midpoint quadrature of both sides).
  const AnalyticTrackParameters p = FraClass(6);
  const double v = 100 * 17.6;
  const double o1 = 0.01 / 12, o2 = 1.0 / 12;
  const int n = 200000;
  double spatial = 0, temporal = 0;
  for (int i = 0; i < n; ++i) {
    const double o = o1 + (o2 - o1) * (i + 0.5) / n;
    spatial += CrosslevelPsd(p, o) * (o2 - o1) / n;
  }
  const double f1 = o1 * v / (2 * kPi), f2 = o2 * v / (2 * kPi);
  TrackInput in(p, 1.0);
  for (int i = 0; i < n; ++i) {
    const double f = f1 + (f2 - f1) * (i + 0.5) / n;
    double sa, sc;
    in.TemporalPsd(f, v, &sa, &sc);
    temporal += sc * (f2 - f1) / n;
  }
  EXPECT_NEAR(temporal / spatial, 1.0, 1e-6);
}

TEST(TrackPsdTest, ScaleMultipliesBothPsds) {
  TrackInput a(FraClass(6), 1.0), b(FraClass(6), 2.5);
  double a1, c1, a2, c2;
  a.TemporalPsd(1.0, 1000.0, &a1, &c1);
  b.TemporalPsd(1.0, 1000.0, &a2, &c2);
  EXPECT_DOUBLE_EQ(a2, 2.5 * a1);
  EXPECT_DOUBLE_EQ(c2, 2.5 * c1);
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(TrackPsdTest, TabulatedCsvReadsAndInterpolatesLogLog) {
  const std::string path = WriteTemp("psd_ok.csv",
                                     "# measured\n"
                                     "wavenumber_rad_per_ft,alignment_in2_per_rad_per_ft,"
                                     "crosslevel_in2_per_rad_per_ft\n"
                                     "0.01,100,10\n0.1,1,0.1\n1.0,0.01,0.001\n");
  const TabulatedSpatialPsd t = TabulatedSpatialPsd::FromCsv(path);
  // Exact at a node (in^2/(rad/in) = 12 x per rad/ft), power law between nodes.
  EXPECT_NEAR(t.Alignment(0.1 / 12) / 12.0, 1.0, 1e-12);
  EXPECT_NEAR(t.Alignment(std::sqrt(0.01 * 0.1) / 12) / 12.0, 10.0, 1e-9);
  EXPECT_NEAR(t.Crosslevel(10.0 / 12) / 12.0, 1e-5, 1e-15);  // extrapolated slope -2
}

TEST(TrackPsdTest, TabulatedCsvErrorsNameFileLineAndColumn) {
  const std::string path = WriteTemp("psd_bad.csv",
                                     "wavelength_ft,alignment_in2_per_rad_per_ft,"
                                     "crosslevel_in2_per_rad_per_ft\n"
                                     "100,1,1\n40,abc,1\n");
  try {
    TabulatedSpatialPsd::FromCsv(path);
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("psd_bad.csv"), std::string::npos) << what;
    EXPECT_EQ(e.where().line, 3) << what;
    EXPECT_NE(what.find("column 2"), std::string::npos) << what;
  }
  const std::string nohdr = WriteTemp("psd_nohdr.csv", "a,b,c\n1,2,3\n");
  EXPECT_THROW(TabulatedSpatialPsd::FromCsv(nohdr), UserError);
  EXPECT_THROW(TabulatedSpatialPsd::FromCsv(testing::TempDir() + "missing.csv"), UserError);
}

TEST(TrackPsdTest, TabulatedTextParsesAsTheFileDoesWithItsLabelInErrors) {
  const std::string text =
      "wavenumber_rad_per_ft,alignment_in2_per_rad_per_ft,crosslevel_in2_per_rad_per_ft\n"
      "0.01,100,10\n0.1,1,0.1\n1.0,0.01,0.001\n";
  const TabulatedSpatialPsd from_text = TabulatedSpatialPsd::ParseCsv(text, "<memory>");
  const TabulatedSpatialPsd from_file =
      TabulatedSpatialPsd::FromCsv(WriteTemp("psd_same.csv", text));
  EXPECT_EQ(from_text.omega(), from_file.omega());
  EXPECT_EQ(from_text.Alignment(0.05 / 12), from_file.Alignment(0.05 / 12));
  try {
    TabulatedSpatialPsd::ParseCsv(text + "2.0,-1,1\n", "<memory>");
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_EQ(e.where().file, "<memory>");
    EXPECT_EQ(e.where().line, 5);
    EXPECT_EQ(e.key(), "track.file");
  }
}

TEST(TrackPsdTest, TabulatedValuesOutOfRangeInInternalUnitsAreUserErrors) {
  const std::string header =
      "wavenumber_rad_per_ft,alignment_in2_per_rad_per_ft,crosslevel_in2_per_rad_per_ft\n";
  // A subnormal wavenumber divides to 0 rad/in; 1e308 in^2/(rad/ft) is inf
  // per rad/in; a subnormal wavelength gives an infinite wavenumber.
  const std::string cases[] = {header + "5e-324,1,1\n1,1,1\n", header + "1,1,1e308\n2,1,1\n",
                               "wavelength_ft,alignment_in2_per_rad_per_ft,"
                               "crosslevel_in2_per_rad_per_ft\n1,1,1\n1e-310,1,1\n"};
  for (const std::string& text : cases) {
    try {
      TabulatedSpatialPsd::ParseCsv(text, "t.csv");
      FAIL() << "expected UserError for " << text;
    } catch (const UserError& e) {
      EXPECT_EQ(e.where().file, "t.csv");
      EXPECT_GT(e.where().line, 1) << e.what();
      EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace railopt::track
