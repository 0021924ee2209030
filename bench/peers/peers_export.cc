// What the peer implementations of bench/peers/ (numpy, scipy) need of the car
// and what the C++ computes on it, as JSON on stdout:
//
//   peers_export frequency [KEY=VALUE ...]   a `vehicle` design
//   peers_export time BINFILE [KEY=VALUE ...] a `vehicle-time` design
//
// The keys are the models' study-file keys, in their units (docs/vehicle.md,
// docs/vehicle-time.md). `frequency` prints the assembled matrices of eq 3.4.2
// (M, C, K, BK, BC, BM, D, the delays, the stroke, accelerometer and passenger
// rows), the controller gains cv, ca, the actuator, the track class, the
// frequency grid's parameters and the C++ evaluation's metrics. `time` prints
// the same matrices and the bump stops and simulation options, writes the
// first realization's track excitation (the samples the C++ integrator reads)
// to BINFILE as little-endian doubles, and runs the C++ car on that track:
// its rms strokes and accelerations, its bump-stop contacts and the CPU time
// of the run. Only what the peers implement is accepted: the continuous
// controller without sensor chain or noise, an analytic track, and (time) an
// ideal actuator. The peers do the frequency loop, the PSDs, the rms and the
// integration themselves (bench/peers/README.md).
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/vehicle/vehicle_model.h>
#include <railopt/vehicle/vehicle_time_model.h>

namespace railopt::vehicle {
namespace {

const SourceLocation kArguments{"<command line>", 1};

// KEY=VALUE in the key's own kind (a real, an integer, a flag or a name).
void SetFromText(const std::string& assignment, ParameterSet* ps, const ParameterSchema& schema) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos) throw UserError(kArguments, assignment, "expected KEY=VALUE");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  const ParameterSpec* spec = schema.Find(key);
  if (!spec) throw UserError(kArguments, key, "unknown key");
  try {
    switch (spec->kind) {
      case ParameterSpec::Kind::kReal:
        ps->Set(key, std::stod(text), kArguments);
        break;
      case ParameterSpec::Kind::kInteger:
        ps->Set(key, static_cast<std::int64_t>(std::stoll(text)), kArguments);
        break;
      case ParameterSpec::Kind::kFlag:
        ps->Set(key, text == "true", kArguments);
        break;
      default:
        ps->Set(key, text, kArguments);
    }
  } catch (const std::logic_error&) {  // std::stod's invalid_argument / out_of_range
    throw UserError(kArguments, key, "not a number: '" + text + "'");
  }
}

std::string Number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

template <class Matrix>
std::string JsonMatrix(const Matrix& m) {
  std::ostringstream out;
  out << "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    out << (r ? ",[" : "[");
    for (Eigen::Index c = 0; c < m.cols(); ++c) out << (c ? "," : "") << Number(m(r, c));
    out << "]";
  }
  out << "]";
  return out.str();
}

template <class Vector, size_t N>
std::string JsonRows(const std::array<Vector, N>& rows) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(N), rows[0].size());
  for (size_t k = 0; k < N; ++k) m.row(static_cast<Eigen::Index>(k)) = rows[k].transpose();
  return JsonMatrix(m);
}

// Refuses what the peers do not implement, naming the key.
void RequirePeerScope(const VehicleDesign& d) {
  if (d.sensor.active() || d.accel_noise_in_s2 > 0.0)
    throw UserError(kArguments, "sensor.filter_hz", "the peers implement no sensor chain or noise");
  if (!d.measured_track.empty() || d.track_class != 6 || d.track_min_wavelength_in > 0.0)
    throw UserError(kArguments, "track.class", "the peers implement the thesis' class 6 only");
  const Actuator::Kind kind = d.actuator.kind;
  if (kind == Actuator::Kind::kMeasured || kind == Actuator::Kind::kPneumatic ||
      d.actuator.conjugated || !d.actuator.lag_acceleration_feedback)
    throw UserError(kArguments, "actuator.dynamics", "the peers implement ideal, lag1 and lag2");
}

const char* ActuatorName(const VehicleDesign& d) {
  if (!d.local_control) return "passive";
  return EnumToName(kActuatorDynamicsNames, d.actuator.kind);
}

// The car's matrices and the design's controller, actuator, track and grid:
// the members of the top-level JSON object (without braces).
std::string DesignJson(const VehicleDesign& d, const LateralMatrices& m) {
  std::ostringstream out;
  out << "\"speed_in_s\":" << Number(m.speed) << ",\"M\":" << JsonMatrix(m.M)
      << ",\"C\":" << JsonMatrix(m.C) << ",\"K\":" << JsonMatrix(m.K)
      << ",\"BK\":" << JsonMatrix(m.BK) << ",\"BC\":" << JsonMatrix(m.BC)
      << ",\"BM\":" << JsonMatrix(m.BM) << ",\"D\":" << JsonMatrix(m.D) << ",\"delay_s\":["
      << Number(m.delay_s[0]) << "," << Number(m.delay_s[1]) << "," << Number(m.delay_s[2]) << ","
      << Number(m.delay_s[3]) << "],\"stroke_x\":" << JsonRows(m.stroke_x)
      << ",\"stroke_u\":" << JsonRows(m.stroke_u)
      << ",\"accelerometer\":" << JsonRows(m.accelerometer)
      << ",\"passenger\":" << JsonRows(m.passenger) << ",\"actuator\":\"" << ActuatorName(d)
      << "\",\"bandwidth_hz\":" << Number(d.actuator.bandwidth_hz)
      << ",\"damping_ratio\":" << Number(d.actuator.damping_ratio)
      << ",\"cv_lbf_s_in\":" << Number(d.cv) << ",\"ca_lbf_s2_in\":" << Number(d.ca)
      << ",\"track_class\":" << d.track_class << ",\"track_scale\":" << Number(d.track_scale)
      << ",\"grid\":{\"f_min_hz\":" << Number(d.grid.f_min_hz)
      << ",\"f_max_hz\":" << Number(d.grid.f_max_hz)
      << ",\"points_per_decade\":" << Number(d.grid.points_per_decade)
      << ",\"split_hz\":" << Number(d.grid.split_hz)
      << ",\"low_points_per_decade\":" << Number(d.grid.low_points_per_decade) << "}";
  return out.str();
}

std::string MetricsJson(const Metrics& metrics) {
  std::ostringstream out;
  out << "{";
  bool first = true;
  for (size_t i = 0; i < metrics.size(); ++i) {
    if (Metrics::IsAbsent(metrics.value(i))) continue;
    out << (first ? "" : ",") << "\"" << metrics.name(i) << "\":" << Number(metrics.value(i));
    first = false;
  }
  out << "}";
  return out.str();
}

int ExportFrequency(const std::vector<std::string>& settings) {
  const VehicleModel model;
  ParameterSet ps(&model.schema());
  for (const std::string& s : settings) SetFromText(s, &ps, model.schema());
  model.Validate(ps);
  VehicleDesign d = DesignFromParameters(ps);
  RequirePeerScope(d);
  d.compute_critical_speed = false;  // the peers compare the frequency loop only
  const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
  const Evaluation e = VehicleModel::EvaluateDesign(d, {});
  if (e.status != EvaluationStatus::kOk)
    throw UserError(kArguments, "design", "the C++ evaluation failed: " + e.reason);
  std::cout << "{" << DesignJson(d, m) << ",\"cpp_metrics\":" << MetricsJson(e.metrics) << "}\n";
  return 0;
}

// The track excitation's samples, signal by signal: the force on each of
// force_dofs(), then each truck's track stroke, then its rate.
void WriteExcitation(const TrackExcitation& track, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw UserError(kArguments, path, "cannot be written");
  std::vector<double> column(static_cast<size_t>(track.samples()));
  auto write = [&](auto sample) {
    for (long i = 0; i < track.samples(); ++i) column[static_cast<size_t>(i)] = sample(i);
    out.write(reinterpret_cast<const char*>(column.data()),
              static_cast<std::streamsize>(column.size() * sizeof(double)));
  };
  for (size_t j = 0; j < track.force_dofs().size(); ++j)
    write([&](long i) { return track.Force(j, i); });
  for (int k = 0; k < 2; ++k) write([&](long i) { return track.Stroke(k, i); });
  for (int k = 0; k < 2; ++k) write([&](long i) { return track.StrokeRate(k, i); });
  if (!out) throw UserError(kArguments, path, "write failed");
}

// Best of `repeats` CPU times of `run` (s; the process's, which runs one
// thread here): on a shared host, CPU time is what the run itself cost.
double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

template <class Run>
double BestCpuTime(int repeats, Run run) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const double start = ProcessCpuSeconds();
    run();
    best = std::min(best, ProcessCpuSeconds() - start);
  }
  return best;
}

std::string RunJson(const TimeDomainCarResult& r, double run_s, double track_s) {
  std::ostringstream out;
  out << "\"cpp_rms_stroke_in\":[" << Number(r.stroke_in[0].RootMeanSquare()) << ","
      << Number(r.stroke_in[1].RootMeanSquare()) << "],\"cpp_rms_accel_g\":["
      << Number(r.accel_g[0].RootMeanSquare()) << "," << Number(r.accel_g[1].RootMeanSquare())
      << "],\"cpp_bumpstop_contacts\":[" << r.bumpstop_contacts[0] << "," << r.bumpstop_contacts[1]
      << "],\"cpp_integrator_steps\":" << r.integration.accepted_steps
      << ",\"cpp_run_cpu_s\":" << Number(run_s) << ",\"cpp_track_cpu_s\":" << Number(track_s);
  return out.str();
}

int ExportTime(const std::string& bin_path, const std::vector<std::string>& settings) {
  const VehicleTimeModel model;
  ParameterSet ps(&model.schema());
  for (const std::string& s : settings) SetFromText(s, &ps, model.schema());
  model.Validate(ps);
  const VehicleTimeDesign d = TimeDesignFromParameters(ps);
  RequirePeerScope(d.car);
  if (d.pneumatic || (d.car.local_control && d.car.actuator.kind != Actuator::Kind::kIdeal))
    throw UserError(kArguments, "actuator.dynamics", "the time-domain peer implements ideal only");
  const TimeDomainCar car(d.car, d.pneumatic, d.sim);
  const TrackExcitationOptions track_options = car.TrackOptions(d.seed);
  const track::TrackInput track_input = d.car.MakeTrack();
  const double track_s = BestCpuTime(3, [&] {
    const TrackExcitation t(car.matrices(), track_input, track_options);
    if (t.samples() == 0) std::abort();  // keeps the construction
  });
  const TrackExcitation track(car.matrices(), track_input, track_options);
  WriteExcitation(track, bin_path);
  TimeDomainCarResult result;
  const double run_s = BestCpuTime(3, [&] { result = car.Run(track); });
  if (!result.ok) throw UserError(kArguments, "design", "the C++ run failed: " + result.reason);
  const TimeDomainOptions& o = d.sim;
  std::ostringstream dofs;
  for (size_t j = 0; j < track.force_dofs().size(); ++j)
    dofs << (j ? "," : "") << track.force_dofs()[j];
  std::cout << "{" << DesignJson(d.car, car.matrices())
            << ",\"duration_s\":" << Number(o.duration_s) << ",\"dt_s\":" << Number(o.dt_s)
            << ",\"warmup_s\":" << Number(o.warmup_s) << ",\"step_s\":" << Number(o.step_s())
            << ",\"bumpstop_clearance_in\":" << Number(o.bumpstops.clearance_in)
            << ",\"bumpstop_stiffness_lbf_in\":" << Number(o.bumpstops.stiffness_lbf_per_in)
            << ",\"track_samples\":" << track.samples()
            << ",\"track_interval_s\":" << Number(track.interval_s()) << ",\"force_dofs\":["
            << dofs.str() << "]," << RunJson(result, run_s, track_s) << "}\n";
  return 0;
}

int Main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "frequency")
    return ExportFrequency({args.begin() + 1, args.end()});
  if (args.size() >= 2 && args[0] == "time")
    return ExportTime(args[1], {args.begin() + 2, args.end()});
  std::cerr << "usage: peers_export frequency [KEY=VALUE ...]\n"
               "       peers_export time BINFILE [KEY=VALUE ...]\n";
  return 2;
}

}  // namespace
}  // namespace railopt::vehicle

int main(int argc, char** argv) {
  try {
    return railopt::vehicle::Main(argc, argv);
  } catch (const railopt::UserError& e) {
    std::cerr << "peers_export: " << e.what() << "\n";
    return 2;
  }
}
