// studies/ride-test-example/: its synthetic time histories (the generator and a
// check that the stored files are what it makes), the ride-test study that
// processes them and the identify study that fits the secondary lateral
// suspension to them from the time histories directly, with a multi-start.
//
// Regenerating the data (after a deliberate change of the truth, the seeds or the
// vehicle model):
//   RAILOPT_REGENERATE_RIDE_TEST_EXAMPLE=1 build/tests/runner/railopt_identify_study_test
//       --gtest_filter='*ExampleDataIsReproducible*'   (one command line)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "test_files.h"
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>
#include <railopt/runner/study/study_file.h>
#include <railopt/signal/time_history.h>

namespace railopt::runner {
namespace {

const std::string kExample = std::string(RAILOPT_SOURCE_DIR) + "/studies/ride-test-example";

// The truth: the Table 2.4.1 car as studies/data/ride-test/amcoach.toml has it
// (k_sy = 24000 lb/ft, c_sy = 1200 lb-s/ft per spring and damper).
constexpr double kKsy = 24000.0, kCsy = 1200.0;

struct ExampleRun {
  const char* file;
  double speed_mph;
  std::uint64_t seed;
};
const ExampleRun kExampleRuns[] = {{"amcoach-60mph.csv", 60.0, 160},
                                   {"amcoach-80mph.csv", 80.0, 180}};

// White accelerometer noise of 1e-9 g^2/Hz at 40 Hz: sqrt(psd fs / 2) rms.
constexpr double kSampleRateHz = 40.0, kNoisePsd = 1e-9;

// The ride test: the time-domain car (model vehicle-time, the same parameters as
// the identify study's model) on a synthesized class 6 track, 150 s sampled at
// 40 Hz after a 5 s warm-up, integrated at 1 ms; the track band-limited to the
// record's 20 Hz Nyquist frequency (the anti-alias filter, on the input), white
// sensor noise on the accelerations.
signal::TimeHistory Generate(const ExampleRun& run) {
  ModelStudy study =
      LoadModelStudy(std::string(RAILOPT_SOURCE_DIR) + "/studies/data/ride-test/amcoach.toml");
  study.model_name = "vehicle-time";
  const SourceLocation truth{"truth", 0};
  const ResolvedModel resolved =
      Resolve(study, {{"operation.speed_mph", run.speed_mph, truth},
                      {"vehicle.ksy", kKsy, truth},
                      {"vehicle.csy", kCsy, truth},
                      {"sim.duration", 155.0, truth},
                      {"sim.warmup", 5.0, truth},
                      {"sim.dt", 1.0 / kSampleRateHz, truth},
                      {"sim.substeps", std::int64_t{25}, truth},
                      {"solver.f_max_hz", kSampleRateHz / 2.0, truth},
                      {"track.seed", static_cast<std::int64_t>(run.seed), truth},
                      {"track.realizations", std::int64_t{2}, truth},
                      {"sensor.accel_noise_g", std::sqrt(kNoisePsd * kSampleRateHz / 2.0), truth}});
  EvaluationOptions options;
  options.record_tables = true;
  const Evaluation ev = resolved.model->Evaluate(resolved.parameters, options);
  RAILOPT_CHECK(ev.ok() && !ev.tables.empty(), "the ride test's car: " + ev.reason);
  const Table& trace = ev.tables.front();
  signal::TimeHistory history;
  history.source = run.file;
  history.sample_rate_hz = kSampleRateHz;
  const std::vector<double>& time = trace.data[0];
  const long first = std::lround(5.0 * kSampleRateHz);  // the warm-up is not recorded
  const size_t last =
      static_cast<size_t>(first) + 6000;  // 150 s (the trace ends at 155 s inclusive)
  for (size_t t = static_cast<size_t>(first); t < last; ++t)
    history.time_s.push_back(time[t] - time[static_cast<size_t>(first)]);
  history.lines.assign(history.time_s.size(), 0);
  for (const char* column : {"front_accel_g", "rear_accel_g"}) {
    const auto at = std::find(trace.columns.begin(), trace.columns.end(), column);
    RAILOPT_CHECK(at != trace.columns.end(), std::string("trace column ") + column);
    const std::vector<double>& values = trace.data[static_cast<size_t>(at - trace.columns.begin())];
    signal::Channel channel;
    std::string error;
    channel.column = *signal::SplitColumnName(column, &error);
    channel.column_index = static_cast<int>(history.channels.size()) + 2;
    channel.values.assign(values.begin() + first, values.begin() + static_cast<long>(last));
    history.channels.push_back(std::move(channel));
  }
  return history;
}

std::vector<std::string> Comments(const ExampleRun& run) {
  return {"SYNTHETIC ride test, NOT measured data: the time-domain 15-DOF car (model",
          "vehicle-time, studies/data/ride-test/amcoach.toml) on class 6 track at " +
              std::to_string(static_cast<int>(run.speed_mph)) +
              " mph, Gaussian track realization, seed " + std::to_string(run.seed) +
              ", band-limited to 20 Hz",
          "truth vehicle.ksy = 24000 lb/ft, vehicle.csy = 1200 lb-s/ft; white noise 1e-9 g^2/Hz",
          "generated by tests/runner/ride_test_example_test.cc (ExampleDataIsReproducible)"};
}

TEST(RideTestExample, ExampleDataIsReproducible) {
  const bool regenerate = std::getenv("RAILOPT_REGENERATE_RIDE_TEST_EXAMPLE") != nullptr;
  for (const ExampleRun& run : kExampleRuns) {
    const signal::TimeHistory generated = Generate(run);
    const std::string path = kExample + "/" + run.file;
    if (regenerate) signal::WriteTimeHistoryCsv(path, generated, Comments(run));
    const signal::TimeHistory stored = signal::ReadTimeHistoryCsv(path);
    ASSERT_EQ(stored.size(), generated.size()) << path;
    ASSERT_EQ(stored.channels.size(), generated.channels.size());
    for (size_t c = 0; c < stored.channels.size(); ++c) {
      double scale = 0.0;
      for (double v : generated.channels[c].values) scale = std::max(scale, std::abs(v));
      for (size_t i = 0; i < stored.size(); ++i) {
        // The file holds 10 significant digits; more means the generator changed.
        ASSERT_NEAR(stored.channels[c].values[i], generated.channels[c].values[i], 1e-8 * scale)
            << path << " sample " << i;
      }
    }
  }
}

TEST(RideTestExample, RideTestStudyProcessesBothRuns) {
  RunOptions options;
  options.show_progress = false;
  const StudyResult result = RunStudy(kExample + "/ride-test.toml", options);
  ASSERT_EQ(result.cases.size(), 2u);
  EXPECT_EQ(result.cases[0].name, "60mph");
  const double* nmv = result.cases[1].evaluation.metrics.Find("en12299_nmv_front_accel");
  ASSERT_NE(nmv, nullptr);
  EXPECT_GT(*nmv, 0.0);
}

TEST(RideTestExample, PsdFilesOfARideTestFeedAnIdentifyStudy) {
  // ride-test --out writes DIR/NAME-psd.csv; an identify study reads it as measured
  // PSDs, with the averages and edof of its comments, and fits as from the time
  // histories themselves (same bins, same dof).
  testing::TempDir dir;
  RunOptions options;
  options.show_progress = false;
  options.threads = 1;
  const StudyResult processed = RunStudy(kExample + "/ride-test.toml", options);
  WriteOutputs(processed, dir.path(), "railopt run ride-test.toml");
  // identify.toml with the PSD files for data and no [welch]: they carry their dof.
  std::string text = testing::ReadText(kExample + "/identify.toml");
  for (const char* speed : {"60", "80"}) {
    const std::string from = "file = \"amcoach-" + std::string(speed) + "mph.csv\"";
    text.replace(text.find(from), from.size(),
                 "file = \"" + dir.path() + "/" + speed + "mph-psd.csv\"");
  }
  const std::string welch = "[welch]\nresolution_hz = 0.2\noverlap = 0.5\n";
  ASSERT_NE(text.find(welch), std::string::npos);
  text.erase(text.find(welch), welch.size());
  const std::string model = "model = \"../";
  text.replace(text.find(model), model.size(), "model = \"" + kExample + "/../");
  const std::string study = dir.Write("from-psd.toml", text);
  const StudyResult from_psd = RunStudy(study, options);
  const StudyResult from_history = RunStudy(kExample + "/identify.toml", options);
  EXPECT_NEAR(from_psd.cases[0].evaluation.metrics.Get("final_cost"),
              from_history.cases[0].evaluation.metrics.Get("final_cost"), 1e-6);
  EXPECT_NEAR((*from_psd.summary)["runs"][0]["edof"].get<double>(),
              (*from_history.summary)["runs"][0]["edof"].get<double>(), 1e-5);
}

TEST(RideTestExample, IdentifyFromTimeHistoriesRecoversTheSecondarySuspension) {
  RunOptions options;
  options.show_progress = false;
  options.threads = 1;
  const StudyResult result = RunStudy(kExample + "/identify.toml", options);
  ASSERT_EQ(result.cases.size(), 1u);
  const CaseResult& fit = result.cases.front();
  ASSERT_TRUE(fit.evaluation.ok()) << fit.evaluation.reason;
  const std::pair<const char*, double> truth[] = {{"vehicle.ksy", kKsy}, {"vehicle.csy", kCsy}};
  for (const auto& [key, value] : truth) {
    double fitted = 0.0;
    for (const auto& [k, v] : fit.inputs) {
      if (k == key) fitted = std::get<double>(v);
    }
    const double se = *fit.evaluation.metrics.Find(std::string(key) + ".std_error");
    EXPECT_NEAR(fitted, value, 0.10 * value) << key;
    EXPECT_LT(std::abs(fitted - value), 3.0 * se) << key << " se " << se;
  }
  // The time histories' PSDs carry the Welch dof (0.2 Hz, 50 % overlap, 59 segments).
  const auto& runs = (*result.summary)["runs"];
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_NEAR(runs[0]["edof"].get<double>(), 36.0 * 59 * 59 / (19.0 * 59 - 1), 0.5);
  // fit.starts = 3: every start's final cost, the best one's the fit's.
  const auto& starts = (*result.summary)["starts"];
  ASSERT_EQ(starts.size(), 3u);
  double least = 1e300;
  for (const auto& s : starts) {
    ASSERT_TRUE(s["final_cost"].is_number());
    least = std::min(least, s["final_cost"].get<double>());
  }
  EXPECT_DOUBLE_EQ(least, *fit.evaluation.metrics.Find("final_cost"));
}

}  // namespace
}  // namespace railopt::runner
