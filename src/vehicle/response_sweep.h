// What the pneumatic car's statistical linearization records of its closed
// loop (docs/full-car-pneumatic.md, "Cost"): at every frequency, the rows of
// each truck's actuator it reads, for each track input kind and for a unit
// injection into each truck's pressure state. The loop at other actuator gains
// is the recorded one with injections into those states
// (pneumatic::PressureInjection), so it follows without a new decomposition:
// per frequency a 2x2 solve for the injections, then the rows.
#pragma once

#include <array>
#include <complex>
#include <vector>

#include <Eigen/Dense>

#include <railopt/pneumatic/linear_actuator.h>
#include <railopt/vehicle/frequency_response.h>

namespace railopt::vehicle {

// The rows of one truck, in the pneumatic convention (pneumatic/
// linear_actuator.h): the valve's area command (in^2), its unit-gain area (in^2:
// the spool's lagged command, or the command itself without a lag), the
// pressure state (psi) and the stroke (in, carbody minus truck).
enum TruckRow : int { kCommandRow = 0, kAreaRow, kPressureRow, kStrokeRow, kNumTruckRows };
using TruckRows = std::array<std::array<std::complex<double>, kNumTruckRows>, 2>;  // front, rear

// The injection into each truck's pressure state (front, rear).
struct Injection {
  std::array<pneumatic::PressureInjection, 2> truck{};
  bool IsZero() const;
};

struct ResponseSweep {
  // The input kinds recorded (InputKind): the track's, and the command
  // noise's when the accelerometers are noisy.
  int kinds = kTrackKinds;
  std::vector<double> frequency_hz;
  // Per kind: the alignment and crosslevel temporal PSDs, the command noise's.
  std::vector<std::array<double, kMaxInputKinds>> input_psd;
  // A PSD's mean square is sum_i mean_square_weight[i] psd[i] (Hz):
  // LogTrapezoidWeights.
  std::vector<double> mean_square_weight;
  std::vector<std::array<TruckRows, kMaxInputKinds>> rows;  // per kind, of the decomposed loop
  // The wheelsets' delays as phases e^{-jw tau_j}.
  std::vector<std::array<std::complex<double>, 4>> phase;
  // transfer[i][k]: the rows per unit injection into truck k's pressure state
  // (kappa_0 times a unit signal: PressureInjection's scale); empty until recorded.
  std::vector<std::array<TruckRows, 2>> transfer;
  // The responses' modal coordinates, per input kind and per truck's unit
  // injection, for FormPsds of the ModalResponse that recorded them:
  // frequency-major (2 nf x modes: row i the real parts at frequency i, row
  // nf + i the imaginary parts).
  std::array<Eigen::MatrixXd, kMaxInputKinds> track_modes;
  std::array<Eigen::MatrixXd, 2> injected_modes;
  // The modal blocks' resolvents, frequency-major (2 nf x blocks).
  Eigen::MatrixXd resolvent;
};

// For every recorded input kind, at every frequency of the sweep: the
// injections u (per truck) that the loop under `injection` adds to the
// recorded one, frequency-major so that adding their modal coordinates is a
// pass over contiguous arrays, and the valve commands of the loop's rows.
// One 2x2 inverse per frequency serves every kind. Vectors keep their
// capacity from one call to the next.
struct InjectedSeries {
  std::array<std::array<std::vector<double>, 2>, kMaxInputKinds> u_re, u_im;  // [kind][truck][i]
  std::array<std::vector<std::array<std::complex<double>, 2>>, kMaxInputKinds> commands;
};
void InjectedSeriesOf(const ResponseSweep& sweep, const Injection& injection, InjectedSeries* out);

// Second moments of one truck's rows under an injection: mean squares of the
// command and the unit-gain area (in^4), the pressure state (psi^2) and the
// stroke (in^2), and the cross moments Re E[x conj(y)].
struct TruckMoments {
  double command = 0.0, area = 0.0, pressure = 0.0, stroke = 0.0;
  double area_pressure = 0.0, area_stroke = 0.0, pressure_stroke = 0.0;
};
std::array<TruckMoments, 2> RowMoments(const ResponseSweep& sweep, const Injection& injection);

// Each truck's force loop broken at its valve, the rest of the loop (the car,
// the other truck) under `injection`, at every frequency of the sweep: the
// open-loop gain L = -T / (1 + T), T the response of the valve's flow term
// ((1 + alpha) a, in the pressure state's units) to an added injection at the
// same point.
std::array<std::vector<std::complex<double>>, 2> ValveLoopGains(const ResponseSweep& sweep,
                                                                const Injection& injection);

// The margins of a loop gain L sampled on a rising frequency grid: the
// smallest phase margin 180 deg + arg L over the crossings of |L| = 1 (180
// when |L| never reaches 1) and the smallest gain margin -20 log10 |L| over
// the crossings of arg L = 180 deg (kNoCrossingDb when there is none);
// crossings interpolated between grid points. A loop above unity gain at
// the grid's end: the phase margin there (an upper bound).
struct LoopMargins {
  double gain_db = 0.0, phase_deg = 0.0;
};
inline constexpr double kNoCrossingDb = 100.0;
LoopMargins MarginsOf(const std::vector<double>& f_hz,
                      const std::vector<std::complex<double>>& loop_gain);

}  // namespace railopt::vehicle
