// Servovalves and the force loop (sections 4.4b, 4.4e, 5.2-5.4, 5.6).
//
// The four-way valve is modelled as two synchronized three-way valves (Figure
// 4.4.5): a signed effective area A (in^2, c_d times the orifice area) > 0 connects
// chamber a to the supply and chamber b to the exhaust, A < 0 the reverse. Units:
// in^2, psia, degR, lbf, lbf/s (weight flow), s.
#pragma once

#include <algorithm>
#include <string>

#include <railopt/core/enum_names.h>
#include <railopt/pneumatic/orifice_flow.h>

namespace railopt::pneumatic {

enum class ValveKind {
  kSpool,     // linear spool: A = kf * force error, saturated at +-max_area (Figure 5.2.1)
  kBangBang,  // solenoid: A in {-max_area, 0, +max_area} (Figures 5.3.1-5.3.2)
};

// valve.kind's names (include/railopt/core/enum_names.h).
inline constexpr EnumName<ValveKind> kValveKindNames[] = {{ValveKind::kSpool, "spool"},
                                                          {ValveKind::kBangBang, "bang-bang"}};
constexpr std::span<const EnumName<ValveKind>> EnumNames(ValveKind) { return kValveKindNames; }

enum class FlowModel {
  kThesis,   // eqs 4.4.10-4.4.12
  kIso6358,  // sonic conductance C (matched to the area's choked flow) and ratio b
};

// Failure states of section 5.6.
enum class Failure {
  kNone,
  kClosed,       // both valves closed: chambers sealed
  kSupply,       // both chambers open to the supply at max area
  kAtmosphere,   // both chambers open to the exhaust at max area
  kSplit,        // chamber a to the supply, chamber b to the exhaust, at max area
  kZeroCommand,  // desired force 0 (accelerometer failure); the force loop still runs
};

enum class ForceFeedback {
  kLoadCell,  // measured force = Pa Apa - Pb Apb (the actual force)
  kPressure,  // estimate (Pa - Pb) Apo with the nominal area (section 5.4)
};

struct SupplyConditions {
  double supply_pressure = 144.7;  // Ps, psia (130 psig), > exhaust_pressure
  double exhaust_pressure = 14.7;  // Pe, psia, > 0
  double temperature = 530.0;      // Ts, degR, > 0: stagnation temperature of all flows
  bool IsValid(std::string* error) const;
};

struct ValveOptions {
  ValveKind kind = ValveKind::kSpool;
  // Saturation (spool) or full opening (bang-bang) effective area, in^2 > 0.
  double max_area = 1.0;
  // Bang-bang: the valve state may change at most once per switch_time (s >= 0);
  // 0 lets it change at every controller sample (the thesis' first, time-step
  // dependent runs of section 5.3).
  double switch_time = 0.0;
  // Bang-bang: |force error| (lbf >= 0) below which the valve closes (Figure 5.3.2).
  double dead_zone = 0.0;
  // Bang-bang: false = a change may happen whenever switch_time has passed since
  // the last change (minimum dwell); true = the valve is clocked, it may change only
  // at t = m * switch_time.
  bool clocked = true;
  FlowModel flow_model = FlowModel::kThesis;
  // ISO 6358 critical pressure ratio b in [0, 1).
  double iso_critical_ratio = 0.528;
  // Spool: corner frequency f_v of the spool's own first-order response (key
  // valve.bandwidth_hz). The spool position, as an effective area s (in^2), follows
  // the saturated command with ds/dt = 2 pi f_v (clamp(k_f e, -max_area, max_area) - s),
  // s(0) = 0, and the valve's area is s. The clamp precedes the lag (the travel
  // stops limit the command, the spool then moves toward it), so |s| <= max_area
  // holds by itself. Ignored by a bang-bang valve (the models reject it there).
  double bandwidth_hz = 0.0;  // spool first-order corner, Hz >= 0; 0 = instantaneous
  bool IsValid(std::string* error) const;
  // True when the spool's first-order response is modelled: a spool valve with
  // bandwidth_hz > 0 (0 = infinite bandwidth, the instantaneous valve).
  bool SpoolLagged() const { return kind == ValveKind::kSpool && bandwidth_hz > 0.0; }
};

// The spool's first-order response: ds/dt for the spool area s (in^2) under the
// area command (in^2, before saturation), corner omega = 2 pi f_v (rad/s).
inline double SpoolAreaRate(double omega, double area_command, double max_area, double s) {
  return omega * (std::clamp(area_command, -max_area, max_area) - s);
}

// Flows of one valve evaluation.
struct ValveFlows {
  double area = 0.0;    // signed effective area after saturation, in^2 (the thesis' Aeff)
  double w_a = 0.0;     // net weight flow into chamber a, lbf/s
  double w_b = 0.0;     // net weight flow into chamber b, lbf/s
  double supply = 0.0;  // weight flow drawn from the supply (Wa1 + Wb1), lbf/s
};

// The two three-way valves between supply, chambers and exhaust.
class ServoValve {
 public:
  ServoValve(const ValveOptions& options, const SupplyConditions& supply, const GasProperties& gas,
             Failure failure);

  // Flows for a signed area command (in^2); saturates at +-max_area. A failure
  // state overrides the command (closed, supply, atmosphere, split). With the
  // spool's first-order response (ValveOptions::SpoolLagged) the caller passes the
  // spool area s, already within +-max_area (the saturation is then a no-op).
  ValveFlows Flows(double area_command, double pa, double pb) const;

  const ValveOptions& options() const { return options_; }
  const OrificeFlow& orifice() const { return orifice_; }

 private:
  double Orifice(double area, double p_from, double p_to, double t_up) const;
  double FillFrom(double area, double p) const;   // supply -> chamber, lbf/s
  double ExhaustTo(double area, double p) const;  // chamber -> exhaust, lbf/s (>0 out)

  ValveOptions options_;
  SupplyConditions supply_;
  OrificeFlow orifice_;
  Failure failure_;
  IsoValve iso_per_area_;  // ISO valve for unit area; scaled by the area
  double inv_sqrt_t_;      // 1/sqrt(T_s)
};

// Solenoid valve state machine: desired state sign(error) outside the dead zone,
// 0 inside; the state changes only if switch_time has passed since the last change
// (section 5.3 "valve speed"; docs/pneumatic.md shows why this, not a rate limit or
// a lag, fits the thesis figures).
class BangBangValve {
 public:
  BangBangValve(double switch_time, double dead_zone, bool clocked = false)
      : switch_time_(switch_time), dead_zone_(dead_zone), clocked_(clocked) {}
  // Called at controller sample times t (s, increasing); error in lbf. Returns the
  // state -1, 0 or +1.
  int Update(double t, double error) {
    const int desired = error > dead_zone_ ? 1 : (error < -dead_zone_ ? -1 : 0);
    if (clocked_ && switch_time_ > 0.0) {
      const double slack = 1.0e-9 * switch_time_;
      if (t + slack >= next_tick_) {
        state_ = desired;
        while (next_tick_ <= t + slack) next_tick_ += switch_time_;
      }
      return state_;
    }
    if (desired != state_ && t - last_change_ >= switch_time_ * (1.0 - 1.0e-9)) {
      state_ = desired;
      last_change_ = t;
    }
    return state_;
  }
  int state() const { return state_; }

 private:
  double switch_time_;
  double dead_zone_;
  bool clocked_;
  int state_ = 0;
  double next_tick_ = 0.0;
  double last_change_ = -1.0e300;
};

// Measured force of the force loop (section 4.4e, 5.4).
inline double MeasuredForce(ForceFeedback feedback, double actual_force, double pa, double pb,
                            double nominal_area) {
  return feedback == ForceFeedback::kLoadCell ? actual_force : (pa - pb) * nominal_area;
}

// The per-step path, inline (see orifice_flow.h).
inline double ServoValve::Orifice(double area, double p_from, double p_to, double t_up) const {
  if (options_.flow_model == FlowModel::kThesis) {
    (void)t_up;  // every flow is at the supply temperature: 1/sqrt(T_s) precomputed
    return orifice_.WeightFlowInvSqrtT(area, p_from, p_to, inv_sqrt_t_);
  }
  IsoValve valve = iso_per_area_;
  valve.sonic_conductance *= area;
  return IsoWeightFlow(valve, orifice_.gas().g, p_from, p_to, t_up);
}

inline double ServoValve::FillFrom(double area, double p) const {
  return Orifice(area, supply_.supply_pressure, p, supply_.temperature);
}

inline double ServoValve::ExhaustTo(double area, double p) const {
  return Orifice(area, p, supply_.exhaust_pressure, supply_.temperature);
}

inline ValveFlows ServoValve::Flows(double area_command, double pa, double pb) const {
  ValveFlows f;
  const double amax = options_.max_area;
  switch (failure_) {
    case Failure::kClosed:
      return f;
    case Failure::kSupply:
      f.area = amax;
      f.w_a = FillFrom(amax, pa);
      f.w_b = FillFrom(amax, pb);
      f.supply = f.w_a + f.w_b;
      return f;
    case Failure::kAtmosphere:
      f.area = amax;
      f.w_a = -ExhaustTo(amax, pa);
      f.w_b = -ExhaustTo(amax, pb);
      return f;
    case Failure::kSplit:
      area_command = amax;
      break;
    case Failure::kNone:
    case Failure::kZeroCommand:
      break;
  }
  // Spool saturation (Figure 5.2.1); AIRMASS.FOR's IF(Aeff.GT.Amax) blocks.
  const double area = std::clamp(area_command, -amax, amax);
  f.area = area;
  if (area > 0.0) {  // a fills from the supply, b exhausts
    f.w_a = FillFrom(area, pa);
    f.w_b = -ExhaustTo(area, pb);
    f.supply = f.w_a;
  } else if (area < 0.0) {  // b fills, a exhausts
    f.w_a = -ExhaustTo(-area, pa);
    f.w_b = FillFrom(-area, pb);
    f.supply = f.w_b;
  }
  return f;
}

}  // namespace railopt::pneumatic
