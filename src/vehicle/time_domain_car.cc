#include "time_domain_car.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>

#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/ride/iso2631.h>
#include <railopt/signal/fft.h>
#include <railopt/vehicle/eigen_analysis.h>
#include <railopt/vehicle/real_eigenvalues.h>
#include <railopt/vehicle/sampled_controller.h>

namespace railopt::vehicle {
namespace {

// Rows of the linear part's outputs, each y = out_z z + out_w w. The first
// kNumStageRows depend on z alone and are what every stage needs.
enum Row : int {
  kFrontStrokeRow = 0,  // the stroke's car part stroke_x x, in
  kRearStrokeRow,
  kFrontStrokeRateRow,
  kRearStrokeRateRow,
  kFrontSensorVelocityRow,  // the local controller's integrated accelerometers, in/s
  kRearSensorVelocityRow,
  kNumStageRows,
  kFrontSensorAccelRow = kNumStageRows,  // and the accelerometers, in/s^2
  kRearSensorAccelRow,
  kNumStateRows,                   // the rows a stage reads: their z parts are formed together
  kFrontAccelRow = kNumStateRows,  // passenger points, in/s^2
  kRearAccelRow,
  kCgAccelRow,
  kFrontForceRow,  // a rational actuator's force f0 (per truck), lbf
  kRearForceRow,
  kNumRows
};

// ISO 2631-1 Wd-weighted rms of a record (m/s^2) through its DFT (Parseval):
// the record is treated as one period, as the synthesized track is.
double WdWeightedRms(const std::vector<double>& record_m_s2, double dt_s) {
  const int n = static_cast<int>(record_m_s2.size());
  if (n < 4) return 0.0;
  const auto spectrum = signal::RealFft::Get(n)->Forward(record_m_s2);
  double sum = 0.0;
  for (size_t k = 1; k < spectrum.size(); ++k) {
    const double f = static_cast<double>(k) / (n * dt_s);
    const double w = ride::WeightingMagnitude(ride::Weighting::kWd, f);
    const bool nyquist = n % 2 == 0 && k == spectrum.size() - 1;
    sum += (nyquist ? 1.0 : 2.0) * std::norm(spectrum[k]) * w * w;
  }
  return std::sqrt(sum) / n;
}

}  // namespace

bool TimeDomainOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return fail("dt must be > 0 s");
  if (!(warmup_s >= 0.0)) return fail("warm-up must be >= 0 s");
  if (!(duration_s > warmup_s) || !std::isfinite(duration_s))
    return fail("duration must exceed the warm-up");
  if (duration_s - warmup_s < 4.0 * dt_s) return fail("fewer than 4 samples after the warm-up");
  if (substeps < 1) return fail("substeps must be >= 1");
  if (!(trace_accel_noise_g >= 0.0)) return fail("sensor noise must be >= 0");
  if (!(bumpstops.clearance_in > 0.0) || !(bumpstops.stiffness_lbf_per_in >= 0.0))
    return fail("bump stops need clearance > 0 and stiffness >= 0");
  return true;
}

struct TimeDomainCar::Plant {
  LateralMatrices m;
  ClosedLoop loop;
  std::vector<int> force_dofs;
  Eigen::MatrixXd g;  // n x r: track forces on force_dofs, then channels f1, f2
  // kNumRows x n, kNumRows x r; row-major, as they are used row by row.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> out_z, out_w;
  bool modal = false;       // the state is T^-1 z (ToModalForm)
  Eigen::MatrixXd modal_a;  // D, when modal
  std::optional<ode::LinearPartRk4> stepper;
  bool local = false;
  double cv = 0.0, ca = 0.0;
  double f_max_hz = 200.0;
  // The pneumatic car's ride controller behind its sensor chain, sampled
  // (sampled_controller.h); a rational actuator carries the chain's rational
  // form in the closed loop instead.
  std::optional<SensorChain> sampled;
  // The accelerometers' noise fed back: its standard deviation per integrator
  // step (in/s^2; 0: none), and whether it enters as the linear part's two
  // last inputs (a rational actuator: ClosedLoop::noise_b) rather than into
  // the pneumatic actuators' command.
  double noise_step_in_s2 = 0.0;
  bool noise_inputs = false;
};

namespace {

// Fills the output rows from the closed loop: x'' is rows 15..29 of z'.
void BuildOutputRows(TimeDomainCar::Plant* p) {
  const Eigen::MatrixXd& a = p->loop.a;
  const long n = a.rows(), r = p->g.cols();
  const Eigen::MatrixXd xdd_z = a.middleRows(kDof, kDof), xdd_w = p->g.middleRows(kDof, kDof);
  p->out_z.setZero(kNumRows, n);
  p->out_w.setZero(kNumRows, r);
  auto acceleration = [&](int row, const Vec15& on_xdd) {
    p->out_z.row(row) = on_xdd.transpose() * xdd_z;
    p->out_w.row(row) = on_xdd.transpose() * xdd_w;
  };
  Vec15 cg = Vec15::Zero();
  cg(kYc) = 1.0;
  acceleration(kFrontAccelRow, p->m.passenger[0]);
  acceleration(kRearAccelRow, p->m.passenger[1]);
  acceleration(kCgAccelRow, cg);
  for (int k = 0; k < 2; ++k) {
    p->out_z.row(kFrontStrokeRow + k).head(kDof) = p->m.stroke_x[k].transpose();
    p->out_z.row(kFrontStrokeRateRow + k).segment(kDof, kDof) = p->m.stroke_x[k].transpose();
    acceleration(kFrontSensorAccelRow + k, p->m.accelerometer[k]);
    p->out_z.row(kFrontSensorVelocityRow + k).segment(kDof, kDof) =
        p->m.accelerometer[k].transpose();
    p->out_z.row(kFrontForceRow + k) = p->loop.force.row(k) + p->loop.force_acc.row(k) * xdd_z;
    p->out_w.row(kFrontForceRow + k) = p->loop.force_acc.row(k) * xdd_w;
  }
}

// The real modal form A = T D T^-1 (balanced pseudo-eigenvectors, D block
// diagonal), so that the step's exponential and products are O(n): the state
// becomes T^-1 z, G becomes T^-1 G and the output rows out_z T. Kept only when
// T is well conditioned (as ModalResponse's bound); else the dense form.
void ToModalForm(TimeDomainCar::Plant* p) {
  constexpr double kMinRcond = 1e-11;
  Eigen::MatrixXd balanced = p->loop.a;
  const Eigen::VectorXd scale = BalanceInPlace(&balanced);
  Eigen::MatrixXd pseudo, d;
  if (!RealPseudoEigen(balanced, &pseudo, &d)) return;
  const Eigen::MatrixXd t = scale.asDiagonal() * pseudo;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(t);
  if (!(lu.rcond() >= kMinRcond) || !t.allFinite()) return;
  p->modal = true;
  p->modal_a = d;
  p->g = lu.solve(p->g);
  p->out_z = p->out_z * t;
}

std::unique_ptr<TimeDomainCar::Plant> MakePlant(const VehicleDesign& d, bool pneumatic,
                                                const TimeDomainOptions& o) {
  auto p = std::make_unique<TimeDomainCar::Plant>();
  p->m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
  p->local = d.local_control;
  p->cv = d.cv;
  p->ca = d.ca;
  p->f_max_hz = d.grid.f_max_hz;
  if (pneumatic && d.local_control && d.sensor.active()) p->sampled = d.sensor;
  // White noise of one-sided density G = rms^2 / band, held over each step h:
  // its density at f << 1/h is 2 sigma^2 h, so sigma^2 = G / (2 h).
  if (d.CommandNoisePsd() > 0.0)
    p->noise_step_in_s2 = d.accel_noise_in_s2 / std::sqrt(2.0 * o.step_s() * d.SensorNoiseBandHz());
  p->noise_inputs = p->noise_step_in_s2 > 0.0 && !pneumatic;
  // The pneumatic actuators act as inputs on the passive car; a rational
  // actuator joins the closed loop.
  const ControlGains gains = pneumatic ? ControlGains{} : d.Gains(p->m);
  p->loop = BuildClosedLoop(p->m, gains, pneumatic ? Actuator{} : d.actuator);
  for (int dof = 0; dof < kDof; ++dof)
    if (!p->m.BK.row(dof).isZero(0.0) || !p->m.BC.row(dof).isZero(0.0) ||
        !p->m.BM.row(dof).isZero(0.0))
      p->force_dofs.push_back(dof);
  const long nf = static_cast<long>(p->force_dofs.size());
  p->g.resize(p->loop.a.rows(), nf + (p->noise_inputs ? 4 : 2));
  for (long j = 0; j < nf; ++j) p->g.col(j) = p->loop.b.col(p->force_dofs[j]);
  for (int k = 0; k < 2; ++k) p->g.col(nf + k) = p->loop.b * p->m.D.col(k);
  if (p->noise_inputs) p->g.rightCols(2) = p->loop.noise_b;
  BuildOutputRows(p.get());
  // The command noise's direct share of the actuator force.
  if (p->noise_inputs)
    p->out_w.block(kFrontForceRow, nf + 2, 2, 2) += p->loop.noise_force.topRows(2);
  ToModalForm(p.get());
  // A stage reads the car through the first kNumStateRows output rows.
  p->stepper.emplace(p->modal ? p->modal_a : p->loop.a, p->g, p->out_z.topRows(kNumStateRows),
                     o.step_s(), o.integrator);
  return p;
}

}  // namespace

TimeDomainCar::TimeDomainCar(const VehicleDesign& design, std::optional<PneumaticTrucks> pneumatic,
                             const TimeDomainOptions& options)
    : options_(options), pneumatic_(std::move(pneumatic)) {
  std::string why;
  if (!options.IsValid(&why)) throw UserError("time-domain car: " + why);
  if (!pneumatic_ && !(design.actuator.kind == Actuator::Kind::kIdeal ||
                       design.actuator.kind == Actuator::Kind::kLag1 ||
                       design.actuator.kind == Actuator::Kind::kLag2))
    throw UserError("time-domain car: the actuator must be ideal, lag1, lag2 or pneumatic");
  plant_ = MakePlant(design, pneumatic_.has_value(), options);
}

TimeDomainCar::~TimeDomainCar() = default;

const LateralMatrices& TimeDomainCar::matrices() const { return plant_->m; }

TrackExcitationOptions TimeDomainCar::TrackOptions(std::uint64_t seed) const {
  TrackExcitationOptions t;
  t.duration_s = options_.duration_s;
  t.interval_s = 0.5 * options_.step_s();
  t.f_max_hz = plant_->f_max_hz;
  t.seed = seed;
  t.ramp_s = 0.5 * options_.warmup_s;  // the second half lets the response settle
  return t;
}

double TimeDomainCar::LinearPartSpectralRadius() const {
  Eigen::MatrixXd a = plant_->loop.a;
  Eigen::VectorXcd lambda;
  RAILOPT_CHECK(RealEigenvalues(&a, &lambda), "eigenvalues of the linear part");
  return lambda.cwiseAbs().maxCoeff();
}

namespace {

// What the step-start evaluation of the inputs leaves for the sample.
struct HeldSample {
  std::array<double, 2> stroke{}, actuator_force{}, bumpstop_force{};  // f0 convention, lbf
  std::array<double, 2> stroke_rate{};                                 // in/s
  std::array<double, 2> area{}, supply_flow{}, command{};              // in^2, lbf/s, in^2
  std::array<double, 2> desired_force{};     // the local law's f_i, f0 convention, lbf
  std::array<double, 2> flow_a{}, flow_b{};  // net weight flows into the chambers, lbf/s
};

// The inputs w of the linear part (track forces, then the channel forces f1,
// f2 of the bump stops and pneumatic actuators) and the pneumatic states'
// rates, for ode::LinearPartRk4.
class CarSystem {
 public:
  CarSystem(const TimeDomainCar::Plant& plant, const TrackExcitation& track,
            const TimeDomainOptions& options, const std::optional<PneumaticTrucks>& pneumatic)
      : plant_(plant),
        track_(track),
        half_step_(0.5 * options.step_s()),
        nf_(static_cast<long>(plant.force_dofs.size())),
        stops_(options.bumpstops),
        noise_rng_(track.seed() ^ 0x2545F4914F6CDD1DULL) {
    if (!pneumatic) return;
    int offset = 0;
    for (int k = 0; k < 2; ++k) {
      actuators_.emplace_back(pneumatic->truck[k]);
      offset_[k] = offset;
      offset += actuators_.back().num_states();
      zero_command_[k] = pneumatic->truck[k].failure == pneumatic::Failure::kZeroCommand;
    }
    filter_offset_ = offset;
    if (plant.sampled) controller_.emplace(*plant.sampled, options.step_s());
  }

  Eigen::VectorXd InitialPneumaticState() const {
    const int filters = controller_ ? 2 * controller_->num_states() : 0;
    Eigen::VectorXd p = Eigen::VectorXd::Zero(filter_offset_ + filters);
    for (size_t k = 0; k < actuators_.size(); ++k) {
      const auto x = actuators_[k].InitialState();
      for (int s = 0; s < actuators_[k].num_states(); ++s) p[offset_[k] + s] = x[s];
    }
    return p;
  }

  // y: the stage's first kNumStateRows outputs' z parts (out_z z).
  void Inputs(long half_step, const Eigen::Ref<const Eigen::VectorXd>& y, const Eigen::VectorXd& p,
              bool step_start, Eigen::VectorXd* w, Eigen::VectorXd* dp) {
    const size_t at = track_.Wrapped(half_step);
    for (long j = 0; j < nf_; ++j) (*w)[j] = track_.ForceAt(static_cast<size_t>(j), at);
    // Each accelerometer's noise, drawn at a step's start and held over it;
    // in the controller's command as C_a n (eq 3.4.3's acceleration term).
    if (step_start && plant_.noise_step_in_s2 > 0.0)
      for (double& n : noise_) n = plant_.noise_step_in_s2 * normal_(noise_rng_);
    if (plant_.noise_inputs)
      for (int k = 0; k < 2; ++k) (*w)[nf_ + 2 + k] = plant_.ca * noise_[k];
    std::array<double, 2> stroke{}, rate{};
    for (int k = 0; k < 2; ++k) {
      stroke[k] = y[kFrontStrokeRow + k] + track_.StrokeAt(k, at);
      rate[k] = y[kFrontStrokeRateRow + k] + track_.StrokeRateAt(k, at);
      const double c = stops_.clearance_in;
      const double bump = stops_.stiffness_lbf_per_in * (stroke[k] - std::clamp(stroke[k], -c, c));
      // The carbody feels -f0: a pneumatic force F on the carbody is f0 = -F.
      const double actuator =
          actuators_.empty() ? 0.0 : -actuators_[k].Force(stroke[k], State(p, k));
      (*w)[nf_ + k] = actuator + bump;
      if (step_start) {
        held_.stroke[k] = stroke[k];
        held_.stroke_rate[k] = rate[k];
        held_.actuator_force[k] = actuator;
        held_.bumpstop_force[k] = bump;
      }
    }
    if (step_start) held_w_ = *w;
    for (size_t k = 0; k < actuators_.size(); ++k) {
      const long row = static_cast<long>(k);
      const double accel =
          y[kFrontSensorAccelRow + row] + plant_.out_w.row(kFrontSensorAccelRow + row).dot(*w);
      const double velocity = y[kFrontSensorVelocityRow + row];
      // The local law's command f_i = C_v v + C_a a (eq 3.4.3) is -F_des on the carbody.
      double command = plant_.local ? plant_.cv * velocity + plant_.ca * accel : 0.0;
      if (plant_.local && plant_.noise_step_in_s2 > 0.0) command += plant_.ca * noise_[k];
      if (controller_)
        command = SampledCommand(static_cast<int>(k), command, half_step, p, step_start, dp);
      const double desired = zero_command_[k] ? 0.0 : -command;
      pneumatic::TruckActuator::State rates{};
      const pneumatic::TruckActuatorSample s =
          actuators_[k].Rates(static_cast<double>(half_step) * half_step_, stroke[k], rate[k],
                              desired, step_start, State(p, k), &rates);
      for (int i = 0; i < actuators_[k].num_states(); ++i) (*dp)[offset_[k] + i] = rates[i];
      if (step_start) {
        held_.area[k] = s.area;
        held_.supply_flow[k] = s.supply_flow;
        held_.command[k] = s.command;
        held_.desired_force[k] = -desired;
        held_.flow_a[k] = s.flow_a;
        held_.flow_b[k] = s.flow_b;
      }
    }
  }

  // The command behind the sensor chain: the filter's rates at this stage,
  // and at a step start the sample the controller applies over the step.
  double SampledCommand(int k, double command, long half_step, const Eigen::VectorXd& p,
                        bool step_start, Eigen::VectorXd* dp) {
    const long at = filter_offset_ + k * controller_->num_states();
    controller_->Rates(p.data() + at, command, dp->data() + at);
    if (step_start)
      applied_[k] = controller_->Step(k, static_cast<double>(half_step) * half_step_,
                                      controller_->Filtered(p.data() + at, command));
    return applied_[k];
  }

  const HeldSample& held() const { return held_; }
  const Eigen::VectorXd& held_inputs() const { return held_w_; }
  bool pneumatic() const { return !actuators_.empty(); }
  const pneumatic::TruckActuator& actuator(int k) const { return actuators_[k]; }
  double Pressure(const Eigen::VectorXd& p, int k, int chamber) const {
    return p[offset_[k] + chamber];
  }

 private:
  pneumatic::TruckActuator::State State(const Eigen::VectorXd& p, size_t k) const {
    pneumatic::TruckActuator::State x{};
    for (int i = 0; i < actuators_[k].num_states(); ++i) x[i] = p[offset_[k] + i];
    return x;
  }

  const TimeDomainCar::Plant& plant_;
  const TrackExcitation& track_;
  double half_step_;
  long nf_;
  BumpStops stops_;
  std::vector<pneumatic::TruckActuator> actuators_;
  std::array<int, 2> offset_{};
  std::array<bool, 2> zero_command_{};
  int filter_offset_ = 0;
  std::optional<SampledController> controller_;
  std::array<double, 2> applied_{};
  std::mt19937_64 noise_rng_;  // the accelerometers' noise fed back
  std::normal_distribution<double> normal_;
  std::array<double, 2> noise_{};
  HeldSample held_;
  Eigen::VectorXd held_w_;
};

}  // namespace

namespace {

const char* const kTraceColumns[] = {"time_s",
                                     "alignment_in",
                                     "crosslevel_in",
                                     "front_accel_g",
                                     "rear_accel_g",
                                     "cg_accel_g",
                                     "front_stroke_in",
                                     "rear_stroke_in",
                                     "front_actuator_force_lb",
                                     "rear_actuator_force_lb",
                                     "front_bumpstop_force_lb",
                                     "rear_bumpstop_force_lb"};
// With pneumatic actuators: the chambers, the valves, and what the diagnosis
// of the linearization reads (the local law's desired force, per actuator as
// the actuator force, the area command before saturation, each chamber's net
// inflow).
const char* const kPneumaticTraceColumns[] = {
    "front_pressure_a_psia",   "front_pressure_b_psia",  "rear_pressure_a_psia",
    "rear_pressure_b_psia",    "front_valve_area_in2",   "rear_valve_area_in2",
    "front_supply_flow_lbm_s", "rear_supply_flow_lbm_s", "front_desired_force_lb",
    "rear_desired_force_lb",   "front_area_command_in2", "rear_area_command_in2",
    "front_flow_a_lbm_s",      "front_flow_b_lbm_s",     "rear_flow_a_lbm_s",
    "rear_flow_b_lbm_s"};
constexpr size_t kNumPneumaticTraceColumns = std::size(kPneumaticTraceColumns);

// The statistics of one run, fed one output sample at a time.
class SampleRecorder {
 public:
  SampleRecorder(const TimeDomainOptions& o, bool record_trace, bool pneumatic, long samples,
                 std::uint64_t seed, TimeDomainCarResult* r)
      : o_(o),
        trace_(record_trace),
        first_kept_(std::lround(o.warmup_s / o.dt_s)),
        r_(r),
        rng_(seed ^ 0xD1B54A32D192ED03ULL) {
    for (auto& record : wd_record_) record.reserve(static_cast<size_t>(samples - first_kept_ + 1));
    if (!trace_) return;
    r->trace.columns.assign(std::begin(kTraceColumns), std::end(kTraceColumns));
    if (pneumatic)
      r->trace.columns.insert(r->trace.columns.end(), std::begin(kPneumaticTraceColumns),
                              std::end(kPneumaticTraceColumns));
    r->trace.data.assign(r->trace.columns.size(), {});
    for (auto& column : r->trace.data) column.reserve(static_cast<size_t>(samples + 1));
  }

  // One sample j: accelerations in/s^2, strokes in, forces lbf per truck,
  // flows lbm/s; `extra` the pneumatic trace columns.
  void Add(long j, const std::array<double, 3>& accel, const HeldSample& h,
           const std::array<double, 2>& truck_force, const std::array<double, 2>& flow,
           const std::array<double, 2>& track,
           const std::array<double, kNumPneumaticTraceColumns>* extra, double max_area) {
    const double g = units::kStandardGravity;
    if (j >= first_kept_) {
      for (int k = 0; k < 2; ++k) {
        r_->accel_g[k].Add(accel[k] / g);
        r_->stroke_in[k].Add(h.stroke[k]);
        r_->stroke_rate_in_s[k].Add(h.stroke_rate[k]);
        r_->actuator_force_lb[k].Add(0.5 * truck_force[k]);
        r_->supply_flow_lbm_s[k].Add(flow[k]);
        r_->valve_area_in2[k].Add(h.area[k]);
        const bool contact = h.bumpstop_force[k] != 0.0;
        if (contact && !in_contact_[k]) ++r_->bumpstop_contacts[k];
        in_contact_[k] = contact;
        if (std::abs(h.command[k]) > max_area) ++r_->saturated_samples[k];
        wd_record_[k].push_back(accel[k] * 0.0254);
      }
      r_->cg_accel_g.Add(accel[2] / g);
    }
    if (!trace_) return;
    const double noise = o_.trace_accel_noise_g;
    auto sensed = [&](double a) { return a / g + (noise > 0.0 ? noise * normal_(rng_) : 0.0); };
    const double row[] = {static_cast<double>(j) * o_.dt_s,
                          track[0],
                          track[1],
                          sensed(accel[0]),
                          sensed(accel[1]),
                          sensed(accel[2]),
                          h.stroke[0],
                          h.stroke[1],
                          0.5 * truck_force[0],
                          0.5 * truck_force[1],
                          h.bumpstop_force[0],
                          h.bumpstop_force[1]};
    size_t c = 0;
    for (double v : row) r_->trace.data[c++].push_back(v);
    if (extra)
      for (double v : *extra) r_->trace.data[c++].push_back(v);
  }

  void Finish() {
    for (int k = 0; k < 2; ++k) r_->wd_rms_m_s2[k] = WdWeightedRms(wd_record_[k], o_.dt_s);
  }

 private:
  const TimeDomainOptions& o_;
  bool trace_;
  long first_kept_;
  TimeDomainCarResult* r_;
  std::array<bool, 2> in_contact_{};
  std::array<std::vector<double>, 2> wd_record_;
  std::mt19937_64 rng_;  // the trace's sensor noise
  std::normal_distribution<double> normal_;
};

// Why a sample stops the run, or empty: a stroke that empties a chamber, a
// non-positive pressure, a stroke that has run away (a diverging integration).
std::string SampleFailure(const CarSystem& system, const Eigen::VectorXd& p, const HeldSample& h,
                          double t, bool* infeasible) {
  constexpr double kRunawayStrokeIn = 100.0;
  auto where = [t](int k) {
    return std::string(k == 0 ? "front" : "rear") + " truck at t = " + std::to_string(t) + " s";
  };
  for (int k = 0; k < 2; ++k) {
    if (!(std::abs(h.stroke[k]) < kRunawayStrokeIn))
      return "diverging integration: stroke " + std::to_string(h.stroke[k]) + " in, " + where(k);
    if (!system.pneumatic()) continue;
    if (std::abs(h.stroke[k]) >= system.actuator(k).StrokeLimit()) {
      *infeasible = true;
      return "stroke " + std::to_string(h.stroke[k]) + " in leaves no chamber volume, " + where(k);
    }
    const pneumatic::ActuatorGeometry& geometry = system.actuator(k).options().geometry;
    if (geometry.kind == pneumatic::ActuatorKind::kCylinder &&
        std::abs(h.stroke[k]) >= geometry.cylinder_half_stroke) {
      *infeasible = true;
      return "stroke " + std::to_string(h.stroke[k]) + " in reaches the cylinder's end stop at " +
             std::to_string(geometry.cylinder_half_stroke) + " in (actuator.travel_in), " +
             where(k);
    }
    if (!(system.Pressure(p, k, 0) > 0.0) || !(system.Pressure(p, k, 1) > 0.0)) {
      // Near the end of its travel a chamber's volume vanishes and eq 4.4.8
      // with it: the design bottoms its actuator (the frequency model cannot
      // see this), rather than the numerics failing.
      const double limit = system.actuator(k).StrokeLimit();
      *infeasible = std::abs(h.stroke[k]) > 0.9 * limit;
      return "chamber pressure not positive at stroke " + std::to_string(h.stroke[k]) +
             " in (the chambers empty at " + std::to_string(limit) + " in), " + where(k);
    }
  }
  return {};
}

}  // namespace

TimeDomainCarResult TimeDomainCar::Run(const TrackExcitation& track, bool record_trace) const {
  const Plant& plant = *plant_;
  RAILOPT_CHECK(
      track.force_dofs() == plant.force_dofs &&
          std::abs(track.interval_s() - 0.5 * options_.step_s()) <= 1e-12 * options_.step_s(),
      "the track excitation must come from TrackOptions()");
  TimeDomainCarResult result;
  CarSystem system(plant, track, options_, pneumatic_);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(plant.loop.a.rows());  // at rest: T^-1 0 = 0
  Eigen::VectorXd p = system.InitialPneumaticState();
  const long samples = std::lround(options_.duration_s / options_.dt_s);
  const int substeps = options_.substeps;
  const double max_area =
      pneumatic_ && pneumatic_->truck[0].valve.kind == pneumatic::ValveKind::kSpool
          ? pneumatic_->truck[0].valve.max_area
          : 1e300;
  const double lbm_per_weight =
      pneumatic_ ? units::kStandardGravity / pneumatic_->truck[0].gas.g : 0.0;
  SampleRecorder recorder(options_, record_trace, system.pneumatic(), samples, track.seed(),
                          &result);
  auto observer = [&](long i, const Eigen::VectorXd& zi, const Eigen::VectorXd& pi) {
    if (i % substeps != 0) return true;
    const long j = i / substeps;
    const HeldSample& h = system.held();
    const Eigen::VectorXd& w = system.held_inputs();
    auto output = [&](int row) {
      return plant.out_z.row(row).dot(zi) + plant.out_w.row(row).dot(w);
    };
    const std::string failure =
        SampleFailure(system, pi, h, static_cast<double>(j) * options_.dt_s, &result.infeasible);
    if (!failure.empty()) {
      result.ok = false;
      result.reason = failure;
      return false;
    }
    const std::array<double, 3> accel = {output(kFrontAccelRow), output(kRearAccelRow),
                                         output(kCgAccelRow)};
    std::array<double, 2> force{}, flow{};
    for (int k = 0; k < 2; ++k) {
      force[k] = system.pneumatic() ? h.actuator_force[k] : output(kFrontForceRow + k);
      flow[k] = h.supply_flow[k] * lbm_per_weight;
    }
    const long track_sample = 2 * i;
    const std::array<double, 2> rails = {track.Alignment(track_sample),
                                         track.Crosslevel(track_sample)};
    std::array<double, kNumPneumaticTraceColumns> extra{};
    if (system.pneumatic())
      extra = {system.Pressure(pi, 0, 0),
               system.Pressure(pi, 0, 1),
               system.Pressure(pi, 1, 0),
               system.Pressure(pi, 1, 1),
               h.area[0],
               h.area[1],
               flow[0],
               flow[1],
               0.5 * h.desired_force[0],
               0.5 * h.desired_force[1],
               h.command[0],
               h.command[1],
               h.flow_a[0] * lbm_per_weight,
               h.flow_b[0] * lbm_per_weight,
               h.flow_a[1] * lbm_per_weight,
               h.flow_b[1] * lbm_per_weight};
    recorder.Add(j, accel, h, force, flow, rails, system.pneumatic() ? &extra : nullptr, max_area);
    return true;
  };
  result.integration = plant.stepper->Integrate(system, z, p, samples * substeps, observer);
  recorder.Finish();
  if (result.ok && !result.integration.ok()) {
    result.ok = false;
    result.reason = "diverging integration: " + result.integration.BriefReport();
  }
  return result;
}

}  // namespace railopt::vehicle
