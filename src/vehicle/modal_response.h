// Frequency response of the closed loop by modal superposition (issue 3,
// "Speed"). One real eigendecomposition of the closed-loop state matrix per
// design, A P = P D (P: real pseudo-eigenvectors, D: 1x1 and 2x2 blocks), then
// at each frequency
//   z(jw) = P (jw I - D)^-1 P^-1 b q(jw),   q(jw) = sum_j e^{-jw tau_j} (BK + jw BC - w^2 BM) u_j
// with P^-1 b BK etc. and the output rows times P formed once: the cost per
// frequency is O(n (inputs + outputs)) instead of a 15x15 complex LU.
// Mathematically identical to the direct solve of eq 3.4.5 (tests compare the
// two); used only when P is well conditioned, else the caller solves directly.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Dense>

#include "track/track_psd.h"
#include "vehicle/eigen_analysis.h"
#include "vehicle/frequency_response.h"
#include "vehicle/lateral_model.h"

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

  // PSDs of every Output at the frequencies f_hz (> 0), as ComputeOutputPsds.
  // Requires ok(). No allocation inside the frequency loop.
  void Compute(const track::TrackInput& track, const std::vector<double>& f_hz,
               OutputPsds* out) const;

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
  // Output rows times P (rows x n, padded to 12 rows for vectorization):
  // accel 0-4, stroke 5-6, force state part 7-8, force acceleration part 9-10.
  // Only an independent subset of the rows is multiplied per frequency
  // (num_basis_ of them, padded to kBasisRows when it fits); combine_ (11 x
  // num_basis_) maps it back to the 11 rows.
  static constexpr int kOutRows = 11, kOutRowsPadded = 12, kBasisRows = 8;
  template <int kRows>
  void FixedAxpy(const Eigen::VectorXd& eta_re, const Eigen::VectorXd& eta_im,
                 Eigen::VectorXd* y_re, Eigen::VectorXd* y_im) const;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic> out_;
  Eigen::MatrixXd combine_;
  int num_basis_ = 0;
  bool has_force_ = false;
  std::array<Vec8, 2> stroke_u_;
  std::array<double, 4> delay_s_{};
  double speed_ = 0.0;
};

}  // namespace railopt::vehicle
