#include "vehicle/modal_response.h"

#include <cmath>
#include <complex>
#include <limits>

#include "core/error.h"
#include "vehicle/real_eigenvalues.h"

namespace railopt::vehicle {
namespace {
constexpr double kTwoPi = 6.283185307179586;
using Cx = std::complex<double>;
}  // namespace

ModalResponse::ModalResponse(const LateralMatrices& m, const ClosedLoop& cl, double min_rcond) {
  n_ = static_cast<int>(cl.a.rows());
  abscissa_ = std::numeric_limits<double>::infinity();
  stroke_u_ = m.stroke_u;
  delay_s_ = m.delay_s;
  speed_ = m.speed;
  if (!cl.a.allFinite()) return;
  // Decompose the balanced matrix B = S^-1 A S (exact power-of-two scaling):
  // A = (S P) D (S P)^-1, and the conditioning of P no longer reflects the
  // units of the states (in, in/s, lbf).
  Eigen::MatrixXd balanced = cl.a;
  const Eigen::VectorXd scale = BalanceInPlace(&balanced);
  Eigen::MatrixXd p, d;
  if (!RealPseudoEigen(balanced, &p, &d)) {  // QR did not converge: Eigen's solver
    Eigen::EigenSolver<Eigen::MatrixXd> es(balanced, /*computeEigenvectors=*/true);
    if (es.info() != Eigen::Success) return;
    p = es.pseudoEigenvectors();
    d = es.pseudoEigenvalueMatrix();
  }
  abscissa_ = d.diagonal().maxCoeff();  // the real parts of the eigenvalues
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(p);
  rcond_ = lu.rcond();
  if (!(rcond_ >= min_rcond) || !p.allFinite()) return;

  for (int i = 0; i < n_;) {
    block_start_.push_back(i);
    block_re_.push_back(d(i, i));
    if (i + 1 < n_ && d(i, i + 1) != 0.0) {
      block_size_.push_back(2);
      block_im_.push_back(d(i, i + 1));
      i += 2;
    } else {
      block_size_.push_back(1);
      block_im_.push_back(0.0);
      i += 1;
    }
  }

  // Modal input columns; all-zero columns (e.g. BM of the alignment) dropped.
  const Eigen::MatrixXd w = lu.solve(scale.cwiseInverse().asDiagonal() * cl.b);  // (SP)^-1 b
  for (int kind = 0; kind < 2; ++kind) {
    std::vector<Eigen::VectorXd> cols;
    for (int order = 0; order < 3; ++order) {
      const auto& bmat = order == 0 ? m.BK : (order == 1 ? m.BC : m.BM);
      for (int j = 0; j < 4; ++j) {
        const int col = 4 * kind + j;
        if (bmat.col(col).isZero(0.0)) continue;
        cols.push_back(w * bmat.col(col));
        columns_[kind].push_back({j, order});
      }
    }
    input_[kind].resize(n_, static_cast<Eigen::Index>(cols.size()));
    for (size_t c = 0; c < cols.size(); ++c)
      input_[kind].col(static_cast<Eigen::Index>(c)) = cols[c];
  }

  // Output rows in z = [x; x'; xi] space.
  Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(kOutRows, n_);
  rows.block(kFrontAccel, 0, 1, kDof) = m.passenger[0].transpose();
  rows.block(kRearAccel, 0, 1, kDof) = m.passenger[1].transpose();
  rows(kCgAccel, kYc) = 1.0;
  rows(kYawAccel, kPsiC) = 1.0;
  rows(kRollAccel, kPhiC) = 1.0;
  rows.block(kFrontStroke, 0, 1, kDof) = m.stroke_x[0].transpose();
  rows.block(kRearStroke, 0, 1, kDof) = m.stroke_x[1].transpose();
  for (int k = 0; k < 2; ++k) {
    rows.row(7 + k) = cl.force.row(k);
    rows.block(9 + k, 0, 1, kDof) = cl.force_acc.row(k);
  }
  has_force_ = !rows.bottomRows(4).isZero(0.0);
  // Many rows are combinations of a few (the passenger points and, for the
  // local controller, the acceleration feedback are combinations of y_c,
  // psi_c, phi_c): keep an independent subset (at most kBasisRows) and the
  // coefficients expressing every row in it, checked to rounding.
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(rows.transpose());
  const Eigen::Index rank = qr.rank();
  Eigen::MatrixXd basis = rows;
  combine_ = Eigen::MatrixXd::Identity(kOutRows, kOutRows);
  if (rank <= kBasisRows) {
    Eigen::MatrixXd sub(rank, n_);
    for (Eigen::Index r = 0; r < rank; ++r)
      sub.row(r) = rows.row(qr.colsPermutation().indices()(r));
    const Eigen::MatrixXd coef =
        sub.transpose().colPivHouseholderQr().solve(rows.transpose()).transpose();  // 11 x rank
    if ((coef * sub - rows).norm() <= 1e-12 * std::max(1.0, rows.norm())) {
      basis = sub;
      combine_ = coef;
    }
  }
  num_basis_ = static_cast<int>(basis.rows());
  out_.setZero(num_basis_ <= kBasisRows ? kBasisRows : kOutRowsPadded, n_);
  out_.topRows(num_basis_) = basis * scale.asDiagonal() * p;  // rows S P
  ok_ = out_.allFinite() && input_[0].allFinite() && input_[1].allFinite();
}

template <int kRows>
void ModalResponse::FixedAxpy(const Eigen::VectorXd& eta_re, const Eigen::VectorXd& eta_im,
                              Eigen::VectorXd* y_re, Eigen::VectorXd* y_im) const {
  // Outputs = rows S P times the modal coordinates: axpy over the modes on
  // fixed-size, vectorized columns.
  Eigen::Matrix<double, kRows, 1> a = Eigen::Matrix<double, kRows, 1>::Zero(), b = a;
  for (int k = 0; k < n_; ++k) {
    const auto col = out_.col(k).template head<kRows>();
    a += eta_re(k) * col;
    b += eta_im(k) * col;
  }
  y_re->head(kRows) = a;
  y_im->head(kRows) = b;
}

void ModalResponse::Compute(const track::TrackInput& track, const std::vector<double>& f_hz,
                            OutputPsds* out) const {
  RAILOPT_CHECK(ok_, "modal response used without a valid decomposition");
  const size_t nf = f_hz.size();
  out->frequency_hz = f_hz;
  for (auto& v : out->psd) v.assign(nf, 0.0);
  out->finite = true;

  // Work space, sized once.
  Eigen::VectorXd q_re(n_), q_im(n_), eta_re(n_), eta_im(n_);
  Eigen::VectorXd y_re(out_.rows()), y_im(out_.rows());
  Eigen::Matrix<double, kOutRows, 1> z_re, z_im;
  const int nblocks = static_cast<int>(block_start_.size());

  for (size_t i = 0; i < nf; ++i) {
    const double w = kTwoPi * f_hz[i];
    const Cx jw(0.0, w);
    Cx ph[4];
    for (int j = 0; j < 4; ++j) ph[j] = std::polar(1.0, -w * delay_s_[static_cast<size_t>(j)]);
    double s[2];
    track.TemporalPsd(f_hz[i], speed_, &s[0], &s[1]);
    for (int kind = 0; kind < 2; ++kind) {
      // q = sum over the modal input columns of (u, jw u or -w^2 u) with the
      // wheelset's delay: axpy on contiguous columns.
      const std::vector<InputColumn>& cols = columns_[kind];
      q_re.setZero();
      q_im.setZero();
      for (size_t c = 0; c < cols.size(); ++c) {
        const Cx pj = ph[cols[c].wheelset];
        const Cx cf = cols[c].order == 0 ? pj : (cols[c].order == 1 ? jw * pj : -(w * w) * pj);
        const auto col = input_[kind].col(static_cast<Eigen::Index>(c));
        q_re += cf.real() * col;
        q_im += cf.imag() * col;
      }
      // Modal coordinates: (jw I - D)^-1 q, block by block (divisions written
      // out: std::complex division guards inf/nan at a high price).
      for (int b = 0; b < nblocks; ++b) {
        const int k = block_start_[static_cast<size_t>(b)];
        const double sr = -block_re_[static_cast<size_t>(b)];  // jw - re = sr + j w
        if (block_size_[static_cast<size_t>(b)] == 1) {
          const double inv = 1.0 / (sr * sr + w * w);
          const double qr = q_re(k), qi = q_im(k);
          eta_re(k) = (qr * sr + qi * w) * inv;
          eta_im(k) = (qi * sr - qr * w) * inv;
        } else {
          // (sI - [re im; -im re])^-1 = [sa im; -im sa] / (sa^2 + im^2).
          const double im = block_im_[static_cast<size_t>(b)];
          const double det_r = sr * sr - w * w + im * im, det_i = 2.0 * sr * w;
          const double inv_abs2 = 1.0 / (det_r * det_r + det_i * det_i);
          const double ir = det_r * inv_abs2, ii = -det_i * inv_abs2;  // 1/det
          const double q0r = q_re(k), q0i = q_im(k), q1r = q_re(k + 1), q1i = q_im(k + 1);
          // n0 = sa q0 + im q1, n1 = sa q1 - im q0 (sa = sr + j w)
          const double n0r = sr * q0r - w * q0i + im * q1r, n0i = sr * q0i + w * q0r + im * q1i;
          const double n1r = sr * q1r - w * q1i - im * q0r, n1i = sr * q1i + w * q1r - im * q0i;
          eta_re(k) = ir * n0r - ii * n0i;
          eta_im(k) = ir * n0i + ii * n0r;
          eta_re(k + 1) = ir * n1r - ii * n1i;
          eta_im(k + 1) = ir * n1i + ii * n1r;
        }
      }
      // Outputs: axpy over the modes on fixed-size columns.
      y_re.setZero();
      y_im.setZero();
      if (out_.rows() == kBasisRows) {
        FixedAxpy<kBasisRows>(eta_re, eta_im, &y_re, &y_im);
      } else {
        FixedAxpy<kOutRowsPadded>(eta_re, eta_im, &y_re, &y_im);
      }
      z_re.noalias() = combine_ * y_re.head(num_basis_);
      z_im.noalias() = combine_ * y_im.head(num_basis_);

      Cx y[kNumOutputs];
      const double w2 = w * w;
      for (int o = 0; o < 5; ++o) y[o] = -w2 * Cx(z_re(o), z_im(o));
      for (int k = 0; k < 2; ++k) {
        Cx feed = 0.0;
        for (int j = 0; j < 4; ++j) feed += ph[j] * stroke_u_[static_cast<size_t>(k)](4 * kind + j);
        const Cx st = Cx(z_re(5 + k), z_im(5 + k)) + feed;
        y[kFrontStroke + k] = st;
        y[kFrontStrokeRate + k] = jw * st;
        y[kFrontForce + k] =
            has_force_ ? Cx(z_re(7 + k), z_im(7 + k)) - w2 * Cx(z_re(9 + k), z_im(9 + k)) : 0.0;
      }
      for (int o = 0; o < kNumOutputs; ++o)
        out->psd[static_cast<size_t>(o)][i] += std::norm(y[o]) * s[kind];
    }
    if (!std::isfinite(out->psd[kFrontAccel][i]) || !std::isfinite(out->psd[kFrontStroke][i]))
      out->finite = false;
  }
}

}  // namespace railopt::vehicle
