// The time-domain form of the ride controller's sensor chain (sensor_chain.h):
// the accelerometers' Butterworth filter integrated with the car, the digital
// controller's samples taken every 1 / control.sample_hz and applied
// control.delay_ms later, held until the next (a true zero-order hold, not
// its rational stand-in). Samples fall on integrator step starts: with the
// step dividing the period and the delay (0.125 ms against 2 ms and 1 ms)
// they are exact; otherwise each lands on the first step start at or after
// its instant.
#pragma once

#include <array>
#include <deque>
#include <utility>

#include <railopt/vehicle/sensor_chain.h>

namespace railopt::vehicle {

class SampledController {
 public:
  SampledController(const SensorChain& chain, double step_s);
  // The filter's states per truck (0 without a filter).
  int num_states() const { return filter_.states(); }
  // Truck k's filter state rates for the command `input` (eq 3.4.3's f_i,
  // computed continuously from the car's state), and its output.
  void Rates(const double* states, double input, double* rates) const;
  double Filtered(const double* states, double input) const;
  // At a step start at time t_s: takes a sample of `filtered` when one is
  // due, and returns the command the actuator receives over the step.
  double Step(int truck, double t_s, double filtered);

 private:
  SensorChain chain_;
  SisoStateSpace filter_;
  double tolerance_s_;
  std::array<double, 2> next_sample_s_{};
  std::array<double, 2> applied_{};
  std::array<std::deque<std::pair<double, double>>, 2> pending_;  // (time taken, value)
};

}  // namespace railopt::vehicle
