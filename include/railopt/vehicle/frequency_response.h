// Frequency-domain solution of the lateral vehicle on random track (thesis
// eqs 3.4.5-3.4.11): at each frequency the complex 15x15 system
//   [K - TF D Kk + jw (C - TF D Kc) - w^2 (M - TF D Km)] x = B(jw) y
// is solved for the alignment and crosslevel inputs (the wheelset delays as
// phase factors exp(-jw tau_j)), and the output PSDs are the sums of the two
// uncorrelated contributions |H|^2 S (eq 3.4.11).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <railopt/track/track_psd.h>
#include <railopt/vehicle/active_control.h>
#include <railopt/vehicle/lateral_model.h>

namespace railopt::vehicle {

// Outputs, internal units. Accelerations in/s^2 (angular rad/s^2), strokes in,
// stroke rates in/s, forces lbf (total per truck = the sum of its two actuators).
enum Output : int {
  kFrontAccel = 0,  // lateral, front passenger point
  kRearAccel,       // lateral, rear passenger point
  kCgAccel,         // lateral, carbody cg
  kYawAccel,        // carbody yaw
  kRollAccel,       // carbody roll
  kFrontStroke,     // secondary lateral stroke, front truck
  kRearStroke,
  kFrontStrokeRate,  // = actuator velocity, front
  kRearStrokeRate,
  kFrontForce,  // actuator force f1 (total on the truck)
  kRearForce,
  kNumOutputs
};
const char* OutputName(Output o);

// The car's uncorrelated inputs: the track's alignment and crosslevel, and
// with a noisy accelerometer (sensor.accel_noise_g) each truck's command
// noise nu_k = C_a n_k, white, entering where the acceleration feedback does
// (ClosedLoop::noise_b). Only the track kinds are present without noise.
enum InputKind : int {
  kAlignmentInput = 0,
  kCrosslevelInput,
  kFrontNoiseInput,
  kRearNoiseInput,
  kMaxInputKinds
};
inline constexpr int kTrackKinds = 2;
// The kinds present: the track's, and the noise's when its PSD is positive.
inline int InputKinds(double command_noise_psd) {
  return command_noise_psd > 0.0 ? int{kMaxInputKinds} : kTrackKinds;
}

// Logarithmic frequency grid.
struct FrequencyGrid {
  double f_min_hz = 0.001;          // > 0; the alignment PSD ~ 1/Omega^2 needs the low end
  double f_max_hz = 200.0;          // > f_min; stroke rate and force need ~200 Hz for 0.1 %
  double points_per_decade = 40.0;  // >= 2, above split_hz
  // Below split_hz (> 0) the spectra are smooth (no mode below ~0.4 Hz), so the
  // grid is coarser there; 0 disables the split. Convergence: docs/vehicle.md.
  double split_hz = 0.1;
  double low_points_per_decade = 10.0;  // >= 2
  bool IsValid(std::string* error) const;
  std::vector<double> Build() const;
};

struct OutputPsds {
  std::vector<double> frequency_hz;
  std::array<std::vector<double>, kNumOutputs> psd;  // one-sided, unit^2/Hz
  // The transfer functions are finite at every frequency (else false).
  bool finite = true;
  // Which method produced them (modal superposition or the direct solve).
  bool modal = false;
  // A stroke-coupled actuator's valve outputs (in^4/Hz), in ValveOutput order;
  // empty vectors otherwise.
  std::array<std::vector<double>, kNumValveOutputs> valve_psd;
};

// How the transfer functions are computed. Both give the same numbers to
// rounding (tests/vehicle/modal_response_test.cc); the modal path is ~10x
// cheaper per frequency.
enum class ResponseMethod {
  kAuto,    // modal superposition when the actuator is rational (or the car
            // passive) and the eigenvector basis is well conditioned; else direct
  kDirect,  // complex 15x15 LU solve of eq 3.4.5 at each frequency (the reference)
};

// Solves at the frequencies `f_hz` (> 0, increasing). `track` gives the
// temporal alignment and crosslevel PSDs at m.speed; `command_noise_psd` the
// one-sided PSD (lbf^2/Hz, flat) of each lateral channel's command noise,
// independent between the channels (0: none; its response is not computed).
void ComputeOutputPsds(const LateralMatrices& m, const ControlGains& gains,
                       const Actuator& actuator, const track::TrackInput& track,
                       const std::vector<double>& f_hz, OutputPsds* out,
                       ResponseMethod method = ResponseMethod::kAuto,
                       double command_noise_psd = 0.0);

// The reference for any rational closed loop (eigen_analysis.h): the complex
// n x n solve (jw I - a) z = b q + input_u u at every frequency, the outputs
// (and a stroke-coupled actuator's valve outputs) formed as in ModalResponse.
struct ClosedLoop;
void ComputeOutputPsdsOfClosedLoop(const LateralMatrices& m, const ClosedLoop& cl,
                                   const track::TrackInput& track, const std::vector<double>& f_hz,
                                   OutputPsds* out, double command_noise_psd = 0.0);

// Output PSDs and their exact derivatives with respect to parameters p_j on
// which the gains depend affinely, G(p) = G0 + sum_j p_j dgains[j] (the local
// controller: dG/dcv, dG/dca). Direct solve only (the reference path): the
// dynamic matrix Z of eq 3.4.5 is affine in the gains, so at every frequency
// dx/dp = -Z^-1 (dZ/dp) x reuses the LU of Z, and
// d|y|^2/dp = 2 Re(conj(y) dy/dp). (*dpsd)[j][o][i] = d psd_o(f_i) / d p_j in
// unit^2/Hz per unit of p_j (internal units, gains as in ControlGains).
using OutputPsdArray = std::array<std::vector<double>, kNumOutputs>;
void ComputeOutputPsdsWithGainDerivatives(const LateralMatrices& m, const ControlGains& gains,
                                          const Actuator& actuator, const track::TrackInput& track,
                                          const std::vector<double>& f_hz,
                                          const std::vector<ControlGains>& dgains, OutputPsds* out,
                                          std::vector<OutputPsdArray>* dpsd);

// Mean square = integral psd df by the trapezoid rule in ln f on the given grid
// (f psd is smooth in ln f; on a uniform log grid the rule converges
// exponentially away from unresolved peaks). unit^2.
double MeanSquareLogTrapezoid(const std::vector<double>& f_hz, const std::vector<double>& psd);
// The same rule as weights: MeanSquareLogTrapezoid(f_hz, psd) = sum_i w_i psd_i
// (to rounding), w_i = f_i (l_i+1 - l_i-1) / 2 with l = ln f, the ends
// taking one interval each. For many mean squares on one grid.
std::vector<double> LogTrapezoidWeights(const std::vector<double>& f_hz);

}  // namespace railopt::vehicle
