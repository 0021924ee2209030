// The nonlinear pneumatic actuator of one truck, for a host model that moves it
// (the time-domain 15-DOF car): the host gives the stroke, its rate and the
// desired force; this gives the force (eq 4.4.1) and advances the chamber
// pressures (eq 4.4.8) and the spool (valve.bandwidth_hz) through the same
// force loop, servovalves, bang-bang state machine and failure states as
// AIRMASS.FOR's single mass (internal::ForceLoop, one copy of that physics).
//
// Convention (AIRMASS.FOR's): stroke y = carbody minus truck (in), force F on
// the carbody (lbf), pressures psia, flows lbf/s of weight, time s.
#pragma once

#include <array>
#include <memory>
#include <string>

#include <railopt/pneumatic/chamber.h>
#include <railopt/pneumatic/orifice_flow.h>
#include <railopt/pneumatic/valve.h>

namespace railopt::pneumatic {

struct TruckActuatorOptions {
  ActuatorGeometry geometry;
  double polytropic_n = 1.4;        // n of eq 4.4.8, [1, 1.4]
  double initial_pressure = 117.2;  // both chambers at t = 0, psia > 0 (eq 4.5.4)
  GasProperties gas;
  SupplyConditions supply;
  ValveOptions valve;  // spool (with bandwidth_hz) or bang-bang
  ForceFeedback feedback = ForceFeedback::kLoadCell;
  Failure failure = Failure::kNone;
  double kf = 0.0003;  // force-loop gain, in^2/lbf >= 0
  bool IsValid(std::string* error) const;
};

// What one evaluation of the actuator gives besides the state rates.
struct TruckActuatorSample {
  double force = 0.0;        // on the carbody, lbf (eq 4.4.1)
  double area = 0.0;         // signed effective valve area after saturation, in^2
  double supply_flow = 0.0;  // weight flow drawn from the supply, lbf/s
  double command = 0.0;      // the area command before saturation, in^2 (bang-bang: +-A_max, 0)
  double flow_a = 0.0;       // net weight flow into chamber a, lbf/s
  double flow_b = 0.0;       // net weight flow into chamber b, lbf/s
};

class TruckActuator {
 public:
  // P_a, P_b and, with the spool's first-order response, the spool area s.
  static constexpr int kMaxStates = 3;
  using State = std::array<double, kMaxStates>;

  explicit TruckActuator(const TruckActuatorOptions& options);  // valid options (checked)
  ~TruckActuator();
  TruckActuator(TruckActuator&&) noexcept;
  TruckActuator& operator=(TruckActuator&&) noexcept;

  // 2, or 3 with the spool's first-order response.
  int num_states() const { return num_states_; }
  // Both chambers at the initial pressure, the spool closed.
  State InitialState() const;
  // Force on the carbody at stroke y (eq 4.4.1).
  double Force(double stroke, const State& x) const;
  // The state's rates at time t for stroke y, stroke rate y' (in/s) and desired
  // force (lbf); the bang-bang valve's state advances only when `update_valve`
  // (the controller's samples).
  TruckActuatorSample Rates(double t, double stroke, double stroke_rate, double desired,
                            bool update_valve, const State& x, State* rates);
  // Largest |stroke| at which both chambers keep a positive volume, in.
  double StrokeLimit() const;
  const TruckActuatorOptions& options() const { return options_; }

 private:
  struct Loop;
  TruckActuatorOptions options_;
  int num_states_ = 2;
  std::unique_ptr<Loop> loop_;
};

}  // namespace railopt::pneumatic
