// Frequency response of the closed loop by modal superposition, for the
// evaluation's speed target. One real eigendecomposition of the closed-loop
// state matrix per design, A P = P D (P: real pseudo-eigenvectors, D: 1x1 and
// 2x2 blocks), then at each frequency
//   z(jw) = P (jw I - D)^-1 P^-1 b q(jw),   q(jw) = sum_j e^{-jw tau_j} (BK + jw BC - w^2 BM) u_j
// with P^-1 b BK etc. and the output rows times P formed once: the cost per
// frequency is O(n (inputs + outputs)) instead of a 15x15 complex LU.
// Mathematically identical to the direct solve of eq 3.4.5 (tests compare the
// two); used only when P is well conditioned, else the caller solves directly.
#pragma once

#include <array>
#include <complex>
#include <vector>

#include <Eigen/Dense>

#include <railopt/track/track_psd.h>
#include <railopt/vehicle/eigen_analysis.h>
#include <railopt/vehicle/frequency_response.h>
#include <railopt/vehicle/lateral_model.h>

namespace railopt::vehicle {

// What the equivalent linearization needs of a closed loop with a
// stroke-coupled actuator at every frequency: the valve commands' responses
// to each track input kind, and to a unit command injected at each truck
// (ClosedLoop::gain_b). With them the commands at another valve gain follow
// without a new decomposition: the gain enters the loop only as the command's
// feedback through gain_b, so per frequency it is a 2x2 solve.
struct ResponseSweep {
  using Commands = std::array<std::complex<double>, 2>;  // front, rear valve command
  std::vector<double> frequency_hz;
  std::vector<std::array<double, 2>> input_psd;  // alignment, crosslevel temporal PSDs
  // A PSD's mean square is sum_i mean_square_weight[i] psd[i] (Hz):
  // LogTrapezoidWeights.
  std::vector<double> mean_square_weight;
  std::vector<std::array<Commands, 2>> command;  // per input kind, at the swept gain
  // The wheelsets' delays as phases e^{-jw tau_j}.
  std::vector<std::array<std::complex<double>, 4>> phase;
  // transfer[i][k]: the commands per unit command injected at truck k; empty
  // until recorded.
  std::vector<std::array<Commands, 2>> transfer;
  // The responses' modal coordinates (real, imaginary parts; column 2 i + kind
  // or 2 i + truck), for FormPsds of the ModalResponse that recorded them.
  std::array<Eigen::MatrixXd, 2> track_modes, injected_modes;
  // The modal blocks' resolvents (real, imaginary parts; block x frequency).
  std::array<Eigen::MatrixXd, 2> resolvents;
};

// Mean squares (in^4) of the front and rear valve commands at gain + delta.
std::array<double, 2> ValveCommandMeanSquares(const ResponseSweep& sweep, double delta);

class ModalResponse {
 public:
  // Decomposes the balanced cl.a (RealPseudoEigen; Eigen::EigenSolver if its QR
  // iteration does not converge). ok() is false when
  // the decomposition failed or the reciprocal condition number of P is below
  // `min_rcond` (nearly defective closed loop): then use the direct solve.
  ModalResponse(const LateralMatrices& m, const ClosedLoop& cl, double min_rcond = 1e-11);

  bool ok() const { return ok_; }
  // Largest real part of the closed-loop eigenvalues (1/s); +inf if the
  // decomposition failed.
  double spectral_abscissa() const { return abscissa_; }
  // Estimate of the reciprocal 1-norm condition number of P.
  double rcond() const { return rcond_; }

  // PSDs of every Output at the frequencies f_hz (> 0), as ComputeOutputPsds.
  // Requires ok(). No allocation inside the frequency loop.
  void Compute(const track::TrackInput& track, const std::vector<double>& f_hz,
               OutputPsds* out) const;
  // The valve commands' responses (stroke-coupled actuator only): two rows
  // per frequency, not the outputs. The injected responses, needed for
  // another gain, are added apart.
  void Record(const track::TrackInput& track, const std::vector<double>& f_hz,
              ResponseSweep* sweep) const;
  void RecordInjections(ResponseSweep* sweep) const;
  // The PSDs of every output of the loop at the sweep's valve gain plus
  // `delta` (delta = 0: the loop decomposed), from this response's recorded
  // sweep: the recorded modal coordinates plus those of the extra command
  // delta c (c from the 2x2 solve), then the output rows.
  void FormPsds(const ResponseSweep& sweep, double delta, OutputPsds* out) const;
  // An upper bound of sup_w ||T(jw)||_2, T the valve commands' response to the
  // injected commands (2x2; stroke-coupled actuator only): by the small-gain
  // theorem the loop at valve gain N + delta is stable when |delta| times it
  // is below 1.
  double InjectionGainBound() const { return injection_gain_bound_; }

 private:
  struct InputColumn {
    int wheelset;  // 0..3: delay tau_j
    int order;     // 0: BK (u), 1: BC (jw u), 2: BM (-w^2 u)
  };
  bool ok_ = false;
  double abscissa_ = 0.0;
  double rcond_ = 0.0;
  int n_ = 0;
  // Modal blocks: block_start_[k], block_size_ 1 (real eigenvalue re_) or 2
  // (re_ +- j im_; D = [re im; -im re]).
  std::vector<int> block_start_, block_size_;
  std::vector<double> block_re_, block_im_;
  // Per input kind (alignment, crosslevel): modal input columns P^-1 b B.. and
  // what each column multiplies.
  Eigen::MatrixXd input_[2];
  std::vector<InputColumn> columns_[2];
  // Output rows (num_rows_ x n): accel 0-4, stroke 5-6, force state part
  // 7-8, force acceleration part 9-10; behind a spool lag the valve areas'
  // state parts 11-12 and acceleration parts 13-14 (the valve commands are
  // command_rows_). Only an independent subset of them is multiplied per
  // frequency: out_ holds its rows times S P (padded to an even count for
  // SSE2 vectorization), combine_dependent_ gives the other rows from it.
  static constexpr int kOutRows = 11, kAreaRows = 4;
  // Every output at one frequency: Output, then ValveOutput.
  using OutputRow = std::array<std::complex<double>, int{kNumOutputs} + int{kNumValveOutputs}>;
  // Work space of one frequency loop, sized once.
  struct Workspace {
    explicit Workspace(const ModalResponse& r);
    Eigen::VectorXd q_re, q_im, eta_re, eta_im, y_re, y_im, z_re, z_im, dependent_re, dependent_im;
    Eigen::VectorXd res_re, res_im;  // Resolvents at the current frequency
  };
  // One frequency loop: visit(i, w, phases[4], track psd[2]), the phases of
  // the wheelsets' delays.
  template <class Visit>
  void Sweep(const track::TrackInput* track, const std::vector<double>& f_hz, Visit&& visit) const;
  // Output PSDs sized to f_hz and zeroed.
  void StartPsds(const std::vector<double>& f_hz, OutputPsds* out) const;
  // Adds the outputs of the modal coordinates eta at w (frequency i, input
  // kind `kind`, its temporal PSD s) to out.
  void AddOutputs(size_t i, double w, const std::complex<double>* phase, int kind, double s,
                  const ResponseSweep::Commands& commands, Workspace* ws, OutputPsds* out) const;
  // The modal input q of track input kind `kind` at w.
  void TrackColumn(double w, const std::complex<double>* phase, int kind, Workspace* ws) const;
  // The valve commands of the modal coordinates eta at w; `phase` adds the direct
  // track feed of kind `kind`, none when null (an injected command).
  ResponseSweep::Commands CommandsOf(double w, const std::complex<double>* phase, int kind,
                                     Workspace* ws) const;
  // The construction's steps: the modal blocks, the modal input columns, the
  // output rows in z = [x; x'; xi] space and their independent basis in modal
  // coordinates.
  void IndexBlocks(const Eigen::MatrixXd& d);
  void BuildInputs(const LateralMatrices& m, const ClosedLoop& cl,
                   const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, const Eigen::VectorXd& scale);
  Eigen::MatrixXd OutputRows(const LateralMatrices& m, const ClosedLoop& cl);
  void BuildOutputs(const Eigen::MatrixXd& rows, const Eigen::VectorXd& scale,
                    const Eigen::MatrixXd& p);
  void BuildCommandRows(const ClosedLoop& cl, const Eigen::VectorXd& scale,
                        const Eigen::MatrixXd& p);
  void BoundInjectionGain(const ClosedLoop& cl, const Eigen::VectorXd& scale,
                          const Eigen::MatrixXd& p);
  void Resolvents(double w, Workspace* ws) const;
  template <bool kRealInput>
  void ModesOf(double w, Workspace* ws) const;
  void Outputs(double w, const std::complex<double>* phase, int kind, const Eigen::VectorXd& z_re,
               const Eigen::VectorXd& z_im, const ResponseSweep::Commands& commands,
               std::complex<double>* y) const;
  template <int kRows>
  void FixedAxpy(const Eigen::VectorXd& eta_re, const Eigen::VectorXd& eta_im,
                 Eigen::VectorXd* y_re, Eigen::VectorXd* y_im) const;
  void Axpy(const Eigen::VectorXd& eta_re, const Eigen::VectorXd& eta_im, Eigen::VectorXd* y_re,
            Eigen::VectorXd* y_im) const;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic> out_;
  // The row of each basis element, the rows that are not in the basis and
  // their coefficients on it.
  std::vector<int> basis_rows_, dependent_rows_;
  Eigen::MatrixXd combine_dependent_;
  int num_rows_ = kOutRows;
  int num_basis_ = 0;
  bool has_force_ = false;
  bool coupled_ = false;
  bool area_rows_ = false;  // the valve areas have rows of their own
  std::array<Vec8, 2> stroke_u_;
  Eigen::MatrixXd force_u_, valve_u_;  // direct track parts (stroke-coupled actuator)
  Eigen::MatrixXd injection_;          // modal columns of ClosedLoop::gain_b
  // The valve commands' rows times S P: state parts (rows 0-1) and
  // acceleration parts (rows 2-3).
  Eigen::Matrix<double, 4, Eigen::Dynamic> command_rows_;
  double injection_gain_bound_ = 0.0;
  std::array<double, 4> delay_s_{};
  double speed_ = 0.0;
};

}  // namespace railopt::vehicle
