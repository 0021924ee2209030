// A 5-minute, 3-channel ride test at 200 Hz (two lateral accelerations in g and
// a suspension stroke in inches, Gaussian with a carbody-like spectrum) turned
// into Welch PSDs (0.2 Hz, Hann, 50 %), chi-square bands, rms, 1/3-octave rms
// and, for the two accelerations, the Wd rms, EN 12299 N_MV and Sperling W_z.
// Target: under 0.1 s. Data generation is outside the timed loop; the CSV
// variant times the reading of the file too.
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <filesystem>
#include <string>

#include <railopt/signal/ride_test.h>
#include <railopt/signal/synthesis.h>

namespace railopt::signal {
namespace {

constexpr double kSampleRateHz = 200.0;
constexpr int kSamples = 60000;  // 5 min

// A lightly damped 1 Hz carbody mode over a flat floor, unit^2/Hz.
ride::Spectrum CarbodyLikeSpectrum(double level) {
  ride::Spectrum s;
  for (double f = 0.0; f <= 100.0; f += 0.05) {
    const double r = f / 1.0;
    s.frequency_hz.push_back(f);
    s.psd.push_back(level * (0.02 + 1.0 / ((1 - r * r) * (1 - r * r) + 0.04 * r * r)));
  }
  return s;
}

TimeHistory FiveMinuteRecord() {
  TimeHistory h;
  h.source = "bench";
  h.header_line = 1;
  h.sample_rate_hz = kSampleRateHz;
  for (int i = 0; i < kSamples; ++i) {
    h.time_s.push_back(i / kSampleRateHz);
    h.lines.push_back(i + 2);
  }
  const char* names[] = {"front_accel_g", "rear_accel_g", "string_pot_in"};
  const double levels[] = {1e-5, 2e-5, 1e-3};
  for (int c = 0; c < 3; ++c) {
    SynthesisOptions o{.sample_rate_hz = kSampleRateHz,
                       .samples = kSamples,
                       .seed = static_cast<std::uint64_t>(c + 1)};
    std::string error;
    h.channels.push_back(Channel{*SplitColumnName(names[c], &error), c + 2,
                                 SynthesizeFromPsd(CarbodyLikeSpectrum(levels[c]), o)});
  }
  return h;
}

void SetCounters(benchmark::State& state, const RideTestAnalysis& a) {
  state.counters["segments"] = a.plan.segments;
  state.counters["channels"] = static_cast<double>(a.channels.size());
  state.counters["target_s"] = 0.1;
}

void BM_RideTestFiveMinutesThreeChannels(benchmark::State& state) {
  const TimeHistory record = FiveMinuteRecord();
  RideTestAnalysis analysis;
  for (auto _ : state) {
    analysis = AnalyzeRideTest(record, RideTestOptions{});
    benchmark::DoNotOptimize(analysis);
  }
  SetCounters(state, analysis);
}
BENCHMARK(BM_RideTestFiveMinutesThreeChannels)->Unit(benchmark::kMillisecond);

void BM_RideTestFiveMinutesThreeChannelsFromCsv(benchmark::State& state) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("railopt-bench-" + std::to_string(::getpid()) + ".csv"))
                               .string();
  WriteTimeHistoryCsv(path, FiveMinuteRecord());
  RideTestAnalysis analysis;
  for (auto _ : state) {
    analysis = AnalyzeRideTest(ReadTimeHistoryCsv(path), RideTestOptions{});
    benchmark::DoNotOptimize(analysis);
  }
  SetCounters(state, analysis);
  std::filesystem::remove(path);
}
BENCHMARK(BM_RideTestFiveMinutesThreeChannelsFromCsv)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace railopt::signal

BENCHMARK_MAIN();
