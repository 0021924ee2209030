// Synthetic ride tests for the identification tests and the section 2.4 data
// (docs/identification.md, "Synthetic ride tests"): the passive vehicle's
// transfer functions from alignment and crosslevel to each output, computed here
// from the public assembled matrices (eq 3.4.5, the passive car; each wheelset's
// input delayed by tau_j), two independent Gaussian track realizations
// synthesized from the temporal track PSDs (signal::SynthesisCoefficients), the
// outputs' time histories from both (so front and rear are correlated as on the
// car), and white sensor noise added. Everything is seeded.
#pragma once

#include <complex>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/signal/csv.h>
#include <railopt/signal/measured_psd.h>
#include <railopt/signal/synthesis.h>
#include <railopt/signal/time_history.h>
#include <railopt/signal/welch.h>
#include <railopt/vehicle/lateral_model.h>
#include <railopt/vehicle/vehicle_model.h>
#include <railopt/vehicle/vehicle_spectra_adapter.h>

namespace railopt::testing {

using Cx = std::complex<double>;

// Transfer of alignment (h_a) and crosslevel (h_c), in in of track, to `output`
// (front_accel_g, rear_accel_g, cg_accel_g, front_stroke_in, rear_stroke_in) at f.
inline void PassiveTransfer(const vehicle::LateralMatrices& m, double f_hz,
                            const std::string& output, Cx* h_a, Cx* h_c) {
  using CMat = Eigen::Matrix<Cx, vehicle::kDof, vehicle::kDof>;
  const double w = 2.0 * 3.141592653589793 * f_hz;
  const Cx jw(0.0, w);
  const CMat z = m.K.cast<Cx>() + jw * m.C.cast<Cx>() - (w * w) * m.M.cast<Cx>();
  Eigen::Matrix<Cx, vehicle::kDof, 2> rhs = Eigen::Matrix<Cx, vehicle::kDof, 2>::Zero();
  Cx stroke_u[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
  for (int j = 0; j < 4; ++j) {
    const Cx phase = std::polar(1.0, -w * m.delay_s[static_cast<size_t>(j)]);
    for (int kind = 0; kind < 2; ++kind) {
      const int col = 4 * kind + j;
      rhs.col(kind) += phase * (m.BK.col(col).cast<Cx>() + jw * m.BC.col(col).cast<Cx>() -
                                (w * w) * m.BM.col(col).cast<Cx>());
      for (int k = 0; k < 2; ++k)
        stroke_u[k][kind] += phase * m.stroke_u[static_cast<size_t>(k)](col);
    }
  }
  const Eigen::Matrix<Cx, vehicle::kDof, 2> x = z.partialPivLu().solve(rhs);
  Cx h[2];
  for (int kind = 0; kind < 2; ++kind) {
    const auto xc = x.col(kind);
    if (output == "front_accel_g" || output == "rear_accel_g" || output == "cg_accel_g") {
      const vehicle::Vec15 row = output == "front_accel_g"  ? m.passenger[0]
                                 : output == "rear_accel_g" ? m.passenger[1]
                                                            : vehicle::Vec15::Unit(vehicle::kYc);
      h[kind] = -(w * w) * row.cast<Cx>().dot(xc) / units::kStandardGravity;
    } else if (output == "front_stroke_in" || output == "rear_stroke_in") {
      const int k = output == "front_stroke_in" ? 0 : 1;
      h[kind] = m.stroke_x[static_cast<size_t>(k)].cast<Cx>().dot(xc) + stroke_u[k][kind];
    } else {
      throw UserError("synthetic ride: unsupported output " + output);
    }
  }
  *h_a = h[0];
  *h_c = h[1];
}

struct SyntheticRideOptions {
  double sample_rate_hz = 40.0;  // Hz: Nyquist 20 Hz, above the 10 Hz fit band
  int samples = 4096;            // 102.4 s at 40 Hz: 20 segments of 5 s (0.2 Hz)
  std::uint64_t seed = 1;
  std::vector<std::string> outputs = {"front_accel_g", "rear_accel_g"};
  // White sensor noise, one-sided PSD per output (unit^2/Hz); empty: none.
  std::vector<double> noise_psd;
};

// Time histories of the passive design's outputs on one track realization.
inline signal::TimeHistory SynthesizeRideTest(const vehicle::VehicleDesign& design,
                                              const SyntheticRideOptions& options) {
  RAILOPT_CHECK(!design.local_control, "synthetic ride tests use the passive car");
  const vehicle::LateralMatrices m =
      vehicle::AssembleLateral(design.vehicle, design.speed_in_per_s, design.model);
  const track::TrackInput track = design.MakeTrack();
  const int n = options.samples;
  const double df = options.sample_rate_hz / n;
  ride::Spectrum alignment, crosslevel;
  for (int k = 1; k <= n / 2; ++k) {
    double sa = 0.0, sc = 0.0;
    track.TemporalPsd(k * df, design.speed_in_per_s, &sa, &sc);
    alignment.frequency_hz.push_back(k * df);
    alignment.psd.push_back(sa);
    crosslevel.frequency_hz.push_back(k * df);
    crosslevel.psd.push_back(sc);
  }
  signal::SynthesisOptions synthesis;
  synthesis.sample_rate_hz = options.sample_rate_hz;
  synthesis.samples = n;
  synthesis.seed = 4 * options.seed;
  const auto xa = signal::SynthesisCoefficients(alignment, synthesis);
  synthesis.seed = 4 * options.seed + 1;
  const auto xc = signal::SynthesisCoefficients(crosslevel, synthesis);

  signal::TimeHistory history;
  history.source = "synthetic";
  history.sample_rate_hz = options.sample_rate_hz;
  for (int t = 0; t < n; ++t) history.time_s.push_back(t / options.sample_rate_hz);
  history.lines.assign(static_cast<size_t>(n), 0);
  for (size_t o = 0; o < options.outputs.size(); ++o) {
    std::vector<Cx> ha(static_cast<size_t>(n / 2 + 1), 0.0),
        hc(static_cast<size_t>(n / 2 + 1), 0.0);
    for (int k = 1; k <= n / 2; ++k) {
      PassiveTransfer(m, k * df, options.outputs[o], &ha[static_cast<size_t>(k)],
                      &hc[static_cast<size_t>(k)]);
    }
    std::vector<double> y = signal::CoefficientsToTimeHistory(xa, n, ha);
    const std::vector<double> yc = signal::CoefficientsToTimeHistory(xc, n, hc);
    for (size_t t = 0; t < y.size(); ++t) y[t] += yc[t];
    if (o < options.noise_psd.size() && options.noise_psd[o] > 0.0) {
      signal::SynthesisOptions noise = synthesis;
      noise.seed = 4 * options.seed + 2 + 1000 * (o + 1);
      const ride::Spectrum flat{{0.0, options.sample_rate_hz / 2.0},
                                {options.noise_psd[o], options.noise_psd[o]}};
      const std::vector<double> e = signal::SynthesizeFromPsd(flat, noise);
      for (size_t t = 0; t < y.size(); ++t) y[t] += e[t];
    }
    signal::Channel channel;
    std::string error;
    const auto name = signal::SplitColumnName(options.outputs[o], &error);
    RAILOPT_CHECK(name.has_value(), error);
    channel.column = *name;
    channel.column_index = static_cast<int>(o) + 2;
    channel.values = std::move(y);
    history.channels.push_back(std::move(channel));
  }
  return history;
}

// The synthetic record through the thesis' Welch processing (0.2 Hz, 20
// independent Hann segments, nu = 40) as a MeasuredPsd.
inline signal::MeasuredPsd RideTestPsd(
    const signal::TimeHistory& history,
    const signal::WelchOptions& welch = signal::WelchOptions::Thesis()) {
  return signal::MeasuredPsdFromWelch(signal::WelchPsd(history, welch), history.source);
}

// The vehicle's output spectra (what VehicleModel::spectral() returns).
inline std::unique_ptr<SpectralModel> MakeVehicleSpectralModel() {
  return std::make_unique<vehicle::VehicleSpectraAdapter>();
}

// The vehicle's parameter schema, built once.
inline const ParameterSchema& VehicleParameterSchema() {
  static const ParameterSchema schema = vehicle::VehicleSchema();
  return schema;
}

}  // namespace railopt::testing
