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

#include "../../../src/vehicle/response_sweep.h"
#include <railopt/track/track_psd.h>
#include <railopt/vehicle/eigen_analysis.h>
#include <railopt/vehicle/frequency_response.h>
#include <railopt/vehicle/lateral_model.h>

namespace railopt::vehicle {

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

  // PSDs of every Output at the frequencies f_hz (> 0), as ComputeOutputPsds
  // (with its command noise). Requires ok(). No allocation inside the
  // frequency loop.
  void Compute(const track::TrackInput& track, const std::vector<double>& f_hz, OutputPsds* out,
               double command_noise_psd = 0.0) const;
  // Each truck's rows (TruckRow; stroke-coupled actuator only) for each input
  // kind (InputKind: the noise's too when command_noise_psd > 0), not the
  // outputs. The responses to injections, needed for any other actuator
  // gains, are added apart.
  void Record(const track::TrackInput& track, const std::vector<double>& f_hz, ResponseSweep* sweep,
              double command_noise_psd = 0.0) const;
  void RecordInjections(ResponseSweep* sweep) const;
  // The PSDs of every output of the loop under `injection` (zero: the loop
  // decomposed), from this response's recorded sweep: the recorded modal
  // coordinates plus those of the injections (InjectedSeriesOf), then the output
  // rows. The valve areas are the unit-gain areas (kAreaRow): the caller
  // scales them by each truck's valve gain.
  void FormPsds(const ResponseSweep& sweep, const Injection& injection, OutputPsds* out) const;
  // An upper bound of sup_w ||T(jw)||_2, T the 2x2 response of the trucks'
  // injection signals to the injections (stroke-coupled actuator only): by
  // the small-gain theorem the loop under `injection` is stable when it is
  // below 1 (the decomposed loop being stable).
  double InjectionGainBound(const Injection& injection) const;
  // The spectral abscissa (1/s) of the loop under `injection`: the
  // eigenvalues of D + B G in the modal coordinates (B the unit injections,
  // G the trucks' signal rows), similar to the loop's state matrix.
  double SpectralAbscissaUnder(const Injection& injection) const;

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
  // truck_rows_). Only an independent subset of them is multiplied per
  // frequency: out_ holds its rows times S P, combine_dependent_ gives the
  // other rows from it.
  static constexpr int kOutRows = 11, kAreaRows = 4;
  // Every output at one frequency: Output, then ValveOutput.
  using OutputRow = std::array<std::complex<double>, int{kNumOutputs} + int{kNumValveOutputs}>;
  using Commands = std::array<std::complex<double>, 2>;  // front, rear valve command
  // The output rows' values at one frequency, sized once.
  struct Workspace {
    explicit Workspace(const ModalResponse& r);
    Eigen::VectorXd z_re, z_im;
  };
  // Frequency-major work of one sweep (modal_response.cc), one per thread.
  struct Batch;
  static Batch& ThreadBatch();
  // The frequencies, phases of the wheelsets' delays, input PSDs (the
  // noise's `noise_psd`) and resolvents of a sweep over f_hz.
  void StartBatch(const track::TrackInput* track, const std::vector<double>& f_hz, double noise_psd,
                  Batch* b) const;
  // The same of a recorded sweep.
  void SweepBatch(const ResponseSweep& sweep, Batch* b) const;
  void Resolvents(Batch* b) const;
  // b's modal inputs -> modal coordinates, at every frequency.
  void ModesInPlace(Batch* b) const;
  // The modal coordinates of input kind `kind` at every frequency.
  void InputModes(int kind, Batch* b) const;
  void OutputProducts(Batch* b) const;
  void TruckProducts(Batch* b) const;
  // The trucks' rows at frequency i; `feed` adds the direct feed of input
  // kind `kind` (none for an injection).
  TruckRows TruckRowsAt(const Batch& b, Eigen::Index i, int kind, bool feed) const;
  // Adds the outputs at frequency i of input kind `kind` to out.
  void AddOutputsAt(const Batch& b, Eigen::Index i, int kind, const Commands& commands,
                    Workspace* ws, OutputPsds* out) const;
  void AddInjectedModes(const ResponseSweep& sweep, const InjectedSeries& series, int kind,
                        Batch* b) const;
  // Output PSDs sized to f_hz and zeroed.
  void StartPsds(const std::vector<double>& f_hz, OutputPsds* out) const;
  // The construction's steps: the modal blocks, the modal input columns, the
  // output rows in z = [x; x'; xi] space and their independent basis in modal
  // coordinates.
  void IndexBlocks(const Eigen::MatrixXd& d);
  void BuildInputs(const LateralMatrices& m, const ClosedLoop& cl,
                   const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, const Eigen::VectorXd& scale);
  Eigen::MatrixXd OutputRows(const LateralMatrices& m, const ClosedLoop& cl);
  void BuildOutputs(const Eigen::MatrixXd& rows, const Eigen::VectorXd& scale,
                    const Eigen::MatrixXd& p);
  void BuildTruckRows(const LateralMatrices& m, const ClosedLoop& cl, const Eigen::VectorXd& scale,
                      const Eigen::MatrixXd& p);
  void IndexTruckRows(const Eigen::MatrixXd& state, const Eigen::MatrixXd& acc,
                      const Eigen::MatrixXd& sp);
  void Outputs(double w, const std::complex<double>* phase, int kind, const Eigen::VectorXd& z_re,
               const Eigen::VectorXd& z_im, const Commands& commands,
               std::complex<double>* y) const;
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
  // The command noise (ClosedLoop::noise_b): modal columns, and its direct
  // feeds to the forces (2 x 2), the valve outputs (ValveOutput x 2) and the
  // trucks' rows (pneumatic convention, 8 x 2).
  Eigen::MatrixXd noise_input_, noise_force_, noise_valve_, noise_feed_;
  // The trucks' rows (TruckRow order, front then rear; pneumatic convention):
  // state parts (rows 0-7) and acceleration parts (rows 8-15). Many are zero
  // (no acceleration part of the pressure and the stroke) or copies (an
  // instantaneous valve's area is its command): truck_rows_ holds the distinct
  // nonzero ones times S P, truck_column_ the column of each of the 16 in
  // TruckProducts (-1: zero). Their direct track feeds: 8 x kTrackInputs.
  static constexpr int kTruckParts = 2 * 2 * kNumTruckRows;
  Eigen::MatrixXd truck_rows_;
  std::array<int, kTruckParts> truck_column_{};
  Eigen::MatrixXd truck_feed_;
  // For InjectionGainBound: per truck the rows of a (its x'' part through the
  // x'' rows of A), p, y and y' on the modal states (rows 4 k + 0..3), and
  // the modal columns of a unit injection (= injection_ up to sign).
  Eigen::Matrix<double, 8, Eigen::Dynamic> bound_rows_;
  std::array<double, 4> delay_s_{};
  double speed_ = 0.0;
};

}  // namespace railopt::vehicle
