// The force loop of the time-domain actuator simulations (sections 4.4e, 4.5b,
// 5.3), internal to src/pneumatic: AIRMASS.FOR's single mass and the
// VALVE.FOR / STROKE.FOR valve-actuator assembly close the same loop, from the
// measured force's error through the valve's area command to its flows, and
// this is its one copy.
#pragma once

#include <cstddef>
#include <numbers>

#include <railopt/pneumatic/chamber.h>
#include <railopt/pneumatic/orifice_flow.h>
#include <railopt/pneumatic/valve.h>

namespace railopt::pneumatic::internal {

// The actuator, its servovalve and bang-bang state machine, for a model whose
// state holds the chamber pressures P_a, P_b at kPressureA and kPressureA + 1
// and, with the spool's first-order response (kLagged), the spool area s right
// after them.
template <std::size_t kPressureA, bool kLagged>
class ForceLoop {
 public:
  static constexpr std::size_t kSpool = kPressureA + 2;  // the state index of s (kLagged)

  // Options: any options struct with the actuator fields (SingleMassOptions,
  // ValveActuatorOptions).
  template <class Options>
  explicit ForceLoop(const Options& o)
      : actuator_(o.geometry),
        valve_(o.valve, o.supply, o.gas, o.failure),
        bang_(o.valve.switch_time, o.valve.dead_zone, o.valve.clocked),
        feedback_(o.feedback),
        kf_(o.kf),
        head_(o.gas.R * o.supply.temperature / o.gas.g),
        spool_omega_(2.0 * std::numbers::pi * o.valve.bandwidth_hz) {}

  // The valve's flows at time t in the state y, the actuator giving `force`
  // (lbf) against `desired` (lbf): the measured force's error sets the area
  // command, the spool's k_f e or the bang-bang state times the full area (that
  // state advances only when `update_valve`, at the controller's samples).
  // Without the spool's response the command is the valve's area; with it the
  // area is s, and the command drives ds/dt (SpoolRate). Either way the command
  // (before saturation) is stored in *command.
  template <class State>
  ValveFlows Flows(double t, const State& y, double desired, double force, bool update_valve,
                   double* command) {
    const double pa = y[kPressureA], pb = y[kPressureA + 1];
    const double error = desired - MeasuredForce(feedback_, force, pa, pb, actuator_.apo());
    const ValveOptions& valve = valve_.options();
    double area_command;
    if (valve.kind == ValveKind::kSpool) {
      area_command = kf_ * error;
    } else {
      const int state = update_valve ? bang_.Update(t, error) : bang_.state();
      area_command = state * valve.max_area;
    }
    *command = area_command;
    if constexpr (kLagged) {
      // A failure state (closed, supply, atmosphere, split) overrides s inside
      // Flows; |s| <= max_area holds as the lag's input is clamped.
      return valve_.Flows(y[kSpool], pa, pb);
    } else {
      return valve_.Flows(area_command, pa, pb);
    }
  }

  // ds/dt = 2 pi f_v (clamp(k_f e) - s) of the spool (kLagged), for the held
  // area command.
  template <class State>
  double SpoolRate(double command, const State& y) const {
    return SpoolAreaRate(spool_omega_, command, valve_.options().max_area, y[kSpool]);
  }

  const Actuator& actuator() const { return actuator_; }
  // H = R T_s / g of eq 4.4.8 (in).
  double head() const { return head_; }

 private:
  Actuator actuator_;
  ServoValve valve_;
  BangBangValve bang_;
  ForceFeedback feedback_;
  double kf_;
  double head_;
  double spool_omega_;  // 2 pi f_v, rad/s
};

}  // namespace railopt::pneumatic::internal
