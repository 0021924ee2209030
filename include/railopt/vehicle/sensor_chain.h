// The high-frequency end of the ride controller's loop: what lies between the
// carbody accelerometer and the actuator's command f_i (eq 3.4.3).
//
//   S(s) = B_n(s / w_f) * ZOH(s) * exp(-s tau),  ZOH(s) = (1 - exp(-s T)) / (s T)
//
// B_n: the accelerometer's Butterworth anti-alias filter of order n at w_f;
// T = 1 / control.sample_hz: the digital controller's zero-order hold; tau:
// its computation delay. The frequency domain composes S into the actuator's
// state space (active_control.h) so that the modal response and the pneumatic
// car's injections hold unchanged: the filter exactly, the hold and the delay
// by Pade approximants of exp(-s T) and exp(-s tau) of order kPadeOrder
// (docs/vehicle.md "Sensor and sampled controller" gives their accuracy). The
// time-domain car samples and delays truly (time_domain_car.cc).
#pragma once

#include <complex>
#include <string>

#include <Eigen/Dense>

namespace railopt::vehicle {

struct SensorChain {
  double filter_hz = 0.0;  // anti-alias filter cut-off (-3 dB), Hz; 0: no filter
  int filter_order = 2;    // Butterworth poles, 1..8
  double sample_hz = 0.0;  // controller sampling rate, Hz; 0: a continuous controller
  double delay_s = 0.0;    // computation delay, s, >= 0
  bool IsValid(std::string* error) const;
  bool active() const { return filter_hz > 0.0 || sample_hz > 0.0 || delay_s > 0.0; }
  // The exact S(jw) (hold and delay transcendental).
  std::complex<double> Response(double omega_rad_s) const;
};

// Order of the Pade approximants of the hold and the delay: the realization's
// error |S_rational - S| stays below 0.6 % of the passband up to the Nyquist
// frequency at the joint study's 500 Hz, 1 ms (sensor_chain_test.cc).
inline constexpr int kPadeOrder = 3;

// A SISO state space x' = a x + b u, y = c x + d u.
struct SisoStateSpace {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  Eigen::RowVectorXd c;
  double d = 1.0;
  int states() const { return static_cast<int>(a.rows()); }
  std::complex<double> Laplace(std::complex<double> s) const;
};

// first then second (the output of `first` drives `second`).
SisoStateSpace Series(const SisoStateSpace& first, const SisoStateSpace& second);
// The rational S: Butterworth, then the hold, then the delay (no states and
// d = 1 when the chain is inactive).
SisoStateSpace RealizeSensorChain(const SensorChain& chain);
// Parts, for tests: the Butterworth filter of order n at w rad/s (unit DC
// gain), and the order-n Pade forms of exp(-s T) and of (1 - exp(-s T)) / (s T).
SisoStateSpace ButterworthFilter(int order, double omega_rad_s);
SisoStateSpace PadeDelay(int order, double delay_s);
SisoStateSpace PadeHold(int order, double period_s);

}  // namespace railopt::vehicle
