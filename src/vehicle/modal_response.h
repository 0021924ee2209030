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

// The complex responses of a closed loop with a stroke-coupled actuator at
// every frequency, to each track input kind and to a unit valve command
// injected at each truck (ClosedLoop::gain_b): with them the outputs at
// another valve gain follow without a new decomposition (the gain enters the
// loop only as the command's feedback through gain_b, so per frequency it is
// a 2x2 solve).
struct ResponseSweep {
  static constexpr int kRows =
      int{kNumOutputs} + int{kNumValveOutputs};  // Output, then ValveOutput
  using Row = std::array<std::complex<double>, kRows>;
  std::vector<double> frequency_hz;
  std::vector<std::array<double, 2>> input_psd;  // alignment, crosslevel temporal PSDs
  std::vector<std::array<Row, 2>> track;         // per input kind
  std::vector<std::array<Row, 2>> injected;      // per truck; empty until recorded
};

// PSDs at the sweep's valve gain plus `delta` (delta = 0: the loop swept).
void FormPsds(const ResponseSweep& sweep, double delta, OutputPsds* out);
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
  // The complex responses behind Compute, kept (stroke-coupled actuator
  // only); the injected responses, needed for another gain, are added apart.
  void Record(const track::TrackInput& track, const std::vector<double>& f_hz,
              ResponseSweep* sweep) const;
  void RecordInjections(ResponseSweep* sweep) const;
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
  // Output rows times P (rows x n, padded to a multiple of 4 for
  // vectorization): accel 0-4, stroke 5-6, force state part 7-8, force
  // acceleration part 9-10; with a stroke-coupled actuator the valve outputs'
  // state parts 11-14 and acceleration parts 15-18. Only an independent subset
  // of the rows is multiplied per frequency (num_basis_ of them); combine_
  // (num_rows_ x num_basis_) maps it back to every row.
  static constexpr int kOutRows = 11, kValveRows = 2 * kNumValveOutputs;
  // One frequency loop: visit(i, psd[2], track rows[2], injected rows[2]);
  // the track rows with a track, else the injected rows.
  template <class Visit>
  void Sweep(const track::TrackInput* track, const std::vector<double>& f_hz, Visit&& visit) const;
  // The construction's steps: the modal blocks, the modal input columns, the
  // output rows in z = [x; x'; xi] space and their independent basis in modal
  // coordinates.
  void IndexBlocks(const Eigen::MatrixXd& d);
  void BuildInputs(const LateralMatrices& m, const ClosedLoop& cl,
                   const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, const Eigen::VectorXd& scale);
  Eigen::MatrixXd OutputRows(const LateralMatrices& m, const ClosedLoop& cl);
  void BuildOutputs(const Eigen::MatrixXd& rows, const Eigen::VectorXd& scale,
                    const Eigen::MatrixXd& p);
  void BoundInjectionGain(const ClosedLoop& cl, const Eigen::VectorXd& scale,
                          const Eigen::MatrixXd& p);
  void ModesOf(double w, const Eigen::VectorXd& q_re, const Eigen::VectorXd& q_im,
               Eigen::VectorXd* eta_re, Eigen::VectorXd* eta_im) const;
  void Outputs(double w, const std::complex<double>* phase, int kind, const Eigen::VectorXd& z_re,
               const Eigen::VectorXd& z_im, std::complex<double>* y) const;
  template <int kRows>
  void FixedAxpy(const Eigen::VectorXd& eta_re, const Eigen::VectorXd& eta_im,
                 Eigen::VectorXd* y_re, Eigen::VectorXd* y_im) const;
  void Axpy(const Eigen::VectorXd& eta_re, const Eigen::VectorXd& eta_im, Eigen::VectorXd* y_re,
            Eigen::VectorXd* y_im) const;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic> out_;
  Eigen::MatrixXd combine_;
  int num_rows_ = kOutRows;
  int num_basis_ = 0;
  bool has_force_ = false;
  bool coupled_ = false;
  std::array<Vec8, 2> stroke_u_;
  Eigen::MatrixXd force_u_, valve_u_;  // direct track parts (stroke-coupled actuator)
  Eigen::MatrixXd injection_;          // modal columns of ClosedLoop::gain_b
  double injection_gain_bound_ = 0.0;
  std::array<double, 4> delay_s_{};
  double speed_ = 0.0;
};

}  // namespace railopt::vehicle
