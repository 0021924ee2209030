// The construction of ModalResponse: the closed loop's real Jordan form, its
// track, noise and injection inputs, the output rows in modal coordinates,
// and the stability of the loop under a pneumatic pressure injection. The
// frequency loop that uses them is modal_response.cc.
#include <railopt/vehicle/modal_response.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/vehicle/real_eigenvalues.h>

namespace railopt::vehicle {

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

  IndexBlocks(d);

  coupled_ = cl.stroke_coupled;
  BuildInputs(m, cl, lu, scale);
  BuildOutputs(OutputRows(m, cl), scale, p);
  if (coupled_) BuildTruckRows(m, cl, scale, p);
}

// The real (1x1) and complex-pair (2x2) blocks of the real Jordan form d.
void ModalResponse::IndexBlocks(const Eigen::MatrixXd& d) {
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
}

void ModalResponse::BuildInputs(const LateralMatrices& m, const ClosedLoop& cl,
                                const Eigen::PartialPivLU<Eigen::MatrixXd>& lu,
                                const Eigen::VectorXd& scale) {
  // Modal input columns; all-zero columns (e.g. BM of the alignment) dropped.
  // A stroke-coupled actuator adds its direct track input (orders 0 and 1).
  Eigen::MatrixXd w, wu[2];  // (SP)^-1 times b and the direct track inputs
  if (coupled_) {            // one solve for every right-hand side
    const Eigen::Index nb = cl.b.cols(), nu = cl.input_u[0].cols(), ng = cl.gain_b.cols();
    Eigen::MatrixXd rhs(n_, nb + 2 * nu + ng);
    rhs << cl.b, cl.input_u[0], cl.input_u[1], cl.gain_b;
    const Eigen::MatrixXd x = lu.solve(scale.cwiseInverse().asDiagonal() * rhs);
    w = x.leftCols(nb);
    wu[0] = x.middleCols(nb, nu);
    wu[1] = x.middleCols(nb + nu, nu);
    injection_ = x.rightCols(ng);
  } else {
    w = lu.solve(scale.cwiseInverse().asDiagonal() * cl.b);
  }
  // Apart from the other columns, so that theirs stay as they were.
  noise_input_ = lu.solve(scale.cwiseInverse().asDiagonal() * cl.noise_b);
  noise_force_ = cl.noise_force.topRows(2);
  if (coupled_) noise_valve_ = cl.noise_extra;
  for (int kind = 0; kind < kTrackKinds; ++kind) {
    std::vector<Eigen::VectorXd> cols;
    for (int order = 0; order < 3; ++order) {
      const auto& bmat = order == 0 ? m.BK : (order == 1 ? m.BC : m.BM);
      for (int j = 0; j < 4; ++j) {
        const int col = 4 * kind + j;
        const bool direct = coupled_ && order < 2 && !cl.input_u[order].col(col).isZero(0.0);
        if (bmat.col(col).isZero(0.0) && !direct) continue;
        Eigen::VectorXd v = w * bmat.col(col);
        if (direct) v += wu[order].col(col);
        cols.push_back(std::move(v));
        columns_[kind].push_back({j, order});
      }
    }
    input_[kind].resize(n_, static_cast<Eigen::Index>(cols.size()));
    for (size_t c = 0; c < cols.size(); ++c)
      input_[kind].col(static_cast<Eigen::Index>(c)) = cols[c];
  }
}

Eigen::MatrixXd ModalResponse::OutputRows(const LateralMatrices& m, const ClosedLoop& cl) {
  // Output rows in z = [x; x'; xi] space. The valve commands are formed apart
  // (truck_rows_); the valve areas need rows of their own only behind a
  // spool lag: an instantaneous valve's area rows are its command rows.
  const auto area = [](const Eigen::MatrixXd& r) { return r.middleRows(kFrontValveArea, 2); };
  const auto command = [](const Eigen::MatrixXd& r) { return r.middleRows(kFrontValveCommand, 2); };
  area_rows_ = coupled_ && !(area(cl.extra) == command(cl.extra) &&
                             area(cl.extra_acc) == command(cl.extra_acc) &&
                             area(cl.extra_u) == command(cl.extra_u));
  num_rows_ = kOutRows + (area_rows_ ? kAreaRows : 0);
  Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(num_rows_, n_);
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
  has_force_ = !rows.block(7, 0, 4, n_).isZero(0.0);
  if (area_rows_) {
    rows.middleRows(kOutRows, 2) = area(cl.extra);
    rows.block(kOutRows + 2, 0, 2, kDof) = area(cl.extra_acc);
  }
  if (coupled_) {
    force_u_ = cl.force_u;
    valve_u_ = cl.extra_u;
  }
  return rows;
}

void ModalResponse::BuildOutputs(const Eigen::MatrixXd& rows, const Eigen::VectorXd& scale,
                                 const Eigen::MatrixXd& p) {
  // Many rows are combinations of a few (the passenger points and, for the
  // local controller, the acceleration feedback are combinations of y_c,
  // psi_c, phi_c): keep an independent subset and the coefficients expressing
  // the other rows in it, checked to rounding. With the pivoted QR
  // rows^T Pi = Q [R11 R12], the dependent rows are (R11^-1 R12)^T times the
  // basis rows.
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(rows.transpose());
  const Eigen::Index rank = qr.rank();
  const auto& order = qr.colsPermutation().indices();
  basis_rows_.resize(static_cast<size_t>(num_rows_));
  for (int r = 0; r < num_rows_; ++r) basis_rows_[static_cast<size_t>(r)] = r;
  dependent_rows_.clear();
  combine_dependent_.resize(0, num_rows_);
  // (Without valve rows, only a subset of at most 8 rows is taken.)
  if (rank < num_rows_ && (coupled_ || rank <= 8)) {
    const Eigen::MatrixXd r = qr.matrixR().topRows(rank);
    const Eigen::MatrixXd coef = r.leftCols(rank)
                                     .triangularView<Eigen::Upper>()
                                     .solve(r.rightCols(num_rows_ - rank))
                                     .transpose();
    Eigen::MatrixXd sub(rank, n_), dependent(num_rows_ - rank, n_);
    for (Eigen::Index k = 0; k < num_rows_; ++k)
      (k < rank ? sub.row(k) : dependent.row(k - rank)) = rows.row(order(k));
    if ((coef * sub - dependent).norm() <= 1e-12 * std::max(1.0, rows.norm())) {
      basis_rows_.assign(order.data(), order.data() + rank);
      dependent_rows_.assign(order.data() + rank, order.data() + num_rows_);
      combine_dependent_ = coef;
    }
  }
  num_basis_ = static_cast<int>(basis_rows_.size());
  Eigen::MatrixXd basis(num_basis_, n_);
  for (int k = 0; k < num_basis_; ++k) basis.row(k) = rows.row(basis_rows_[static_cast<size_t>(k)]);
  out_ = basis * scale.asDiagonal() * p;  // rows S P
  ok_ = out_.allFinite() && input_[0].allFinite() && input_[1].allFinite() &&
        noise_input_.allFinite();
}

void ModalResponse::BuildTruckRows(const LateralMatrices& m, const ClosedLoop& cl,
                                   const Eigen::VectorXd& scale, const Eigen::MatrixXd& p) {
  // One actuator per truck (both lateral channels used), ns states each: the
  // sensor chain's, the pressure state, the spool's lagged command
  // (response_sweep.h).
  const int ns = (n_ - 2 * kDof) / 2;
  RAILOPT_CHECK(ns >= 1 && 2 * kDof + 2 * ns == n_, "a stroke-coupled actuator on both trucks");
  const bool lagged = cl.spool_state >= 0;
  // z-space rows in the vehicle convention (x'' parts apart), then the
  // pneumatic convention: the actuator's states and command change sign, the
  // stroke does not.
  Eigen::MatrixXd state = Eigen::MatrixXd::Zero(2 * kNumTruckRows, n_);
  Eigen::MatrixXd acc = Eigen::MatrixXd::Zero(2 * kNumTruckRows, kDof);
  truck_feed_ = Eigen::MatrixXd::Zero(2 * kNumTruckRows, kTrackInputs);
  noise_feed_ = Eigen::MatrixXd::Zero(2 * kNumTruckRows, 2);
  for (int k = 0; k < 2; ++k) {
    const int base = kNumTruckRows * k, cmd = kFrontValveCommand + k;
    state.row(base + kCommandRow) = -cl.extra.row(cmd);
    acc.row(base + kCommandRow) = -cl.extra_acc.row(cmd);
    truck_feed_.row(base + kCommandRow) = -cl.extra_u.row(cmd);
    noise_feed_.row(base + kCommandRow) = -cl.noise_extra.row(cmd);
    if (lagged) {
      state(base + kAreaRow, 2 * kDof + k * ns + cl.spool_state) = -1.0;
    } else {
      state.row(base + kAreaRow) = state.row(base + kCommandRow);
      acc.row(base + kAreaRow) = acc.row(base + kCommandRow);
      truck_feed_.row(base + kAreaRow) = truck_feed_.row(base + kCommandRow);
      noise_feed_.row(base + kAreaRow) = noise_feed_.row(base + kCommandRow);
    }
    state(base + kPressureRow, 2 * kDof + k * ns + cl.pressure_state) = -1.0;
    state.block(base + kStrokeRow, 0, 1, kDof) = m.stroke_x[static_cast<size_t>(k)].transpose();
    truck_feed_.row(base + kStrokeRow) = m.stroke_u[static_cast<size_t>(k)].transpose();
  }
  const Eigen::MatrixXd sp = scale.asDiagonal() * p;
  IndexTruckRows(state, acc, sp);
  // The bound's rows: a with its x'' part through the x'' rows of A (the
  // injection does not enter them), p, y and y' = the stroke row on x'.
  const Eigen::MatrixXd a_rows = state + acc * cl.a.middleRows(kDof, kDof);
  Eigen::MatrixXd bound = Eigen::MatrixXd::Zero(8, n_);
  for (int k = 0; k < 2; ++k) {
    const int base = kNumTruckRows * k;
    bound.row(4 * k + 0) = a_rows.row(base + kAreaRow);
    bound.row(4 * k + 1) = state.row(base + kPressureRow);
    bound.row(4 * k + 2) = state.row(base + kStrokeRow);
    bound.block(4 * k + 3, kDof, 1, kDof) = m.stroke_x[static_cast<size_t>(k)].transpose();
  }
  bound_rows_ = bound * sp;
  ok_ = ok_ && truck_rows_.allFinite() && bound_rows_.allFinite();
}

// The distinct nonzero rows of [state; acc] in modal coordinates (the
// acceleration parts through the x'' part of S P), and where each of the
// kTruckParts rows reads its value; a copy reads its original's column,
// so that its value is the same to the bit.
void ModalResponse::IndexTruckRows(const Eigen::MatrixXd& state, const Eigen::MatrixXd& acc,
                                   const Eigen::MatrixXd& sp) {
  std::vector<Eigen::RowVectorXd> distinct;  // in modal coordinates
  const auto index = [&](const Eigen::MatrixXd& rows, const Eigen::MatrixXd& modal, int first) {
    for (int r = 0; r < rows.rows(); ++r) {
      int& column = truck_column_[static_cast<size_t>(first + r)];
      column = -1;
      if (rows.row(r).isZero(0.0)) continue;
      for (int q = 0; q < r && column < 0; ++q)
        if (rows.row(q) == rows.row(r)) column = truck_column_[static_cast<size_t>(first + q)];
      if (column >= 0) continue;
      column = static_cast<int>(distinct.size());
      distinct.push_back(modal.row(r));
    }
  };
  index(state, state * sp, 0);
  index(acc, acc * sp.topRows(kDof), 2 * kNumTruckRows);
  truck_rows_.resize(static_cast<Eigen::Index>(distinct.size()), n_);
  for (size_t c = 0; c < distinct.size(); ++c)
    truck_rows_.row(static_cast<Eigen::Index>(c)) = distinct[c];
}

namespace {
// G: each truck's injection signal alpha a + lambda p + nu y + mu y' on the
// modal states, from the bound's rows (4 per truck).
Eigen::Matrix<double, 2, Eigen::Dynamic> SignalRows(
    const Eigen::Matrix<double, 8, Eigen::Dynamic>& rows, const Injection& injection) {
  Eigen::Matrix<double, 2, Eigen::Dynamic> g(2, rows.cols());
  for (int k = 0; k < 2; ++k) {
    const pneumatic::PressureInjection& c = injection.truck[static_cast<size_t>(k)];
    g.row(k) = c.alpha * rows.row(4 * k) + c.lambda * rows.row(4 * k + 1) +
               c.nu * rows.row(4 * k + 2) + c.mu * rows.row(4 * k + 3);
  }
  return g;
}
}  // namespace

double ModalResponse::SpectralAbscissaUnder(const Injection& injection) const {
  RAILOPT_CHECK(coupled_ && ok_, "an injection needs a decomposed stroke-coupled loop");
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n_, n_);
  for (size_t b = 0; b < block_start_.size(); ++b) {
    const int k = block_start_[b];
    a(k, k) = block_re_[b];
    if (block_size_[b] == 2) {
      a(k, k + 1) = block_im_[b];
      a(k + 1, k) = -block_im_[b];
      a(k + 1, k + 1) = block_re_[b];
    }
  }
  // The unit pneumatic injection's modal columns are -injection_ (RecordInjections).
  a.noalias() -= injection_ * SignalRows(bound_rows_, injection);
  return SpectralAbscissa(a);
}

double ModalResponse::InjectionGainBound(const Injection& injection) const {
  // T(s) = G (sI - A)^-1 B, G the trucks' injection signals' rows, B the unit
  // injections. In modal coordinates T(s) = sum over blocks G_k (sI - D_k)^-1
  // B_k with D_k normal, so ||(jw I - D_k)^-1|| <= 1 / |Re lambda_k| for every w.
  RAILOPT_CHECK(coupled_, "an injection needs a stroke-coupled actuator");
  const Eigen::Matrix<double, 2, Eigen::Dynamic> g = SignalRows(bound_rows_, injection);
  double bound = 0.0;
  for (size_t b = 0; b < block_start_.size(); ++b) {
    const int k = block_start_[b], size = block_size_[b];
    if (!(block_re_[b] < 0.0)) return std::numeric_limits<double>::infinity();
    bound += g.middleCols(k, size).norm() * injection_.middleRows(k, size).norm() / -block_re_[b];
  }
  return bound;
}

}  // namespace railopt::vehicle
