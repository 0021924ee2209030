#include <railopt/ode/linear_part_rk4.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <railopt/core/error.h>

namespace railopt::ode {
namespace {

// The 1x1 and 2x2 diagonal blocks of `a` (start index and size), or empty when
// an entry outside them is nonzero.
std::vector<std::pair<int, int>> DiagonalBlocks(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  std::vector<std::pair<int, int>> blocks;
  for (int k = 0; k < n;) {
    const int size = k + 1 < n && (a(k, k + 1) != 0.0 || a(k + 1, k) != 0.0) ? 2 : 1;
    blocks.emplace_back(k, size);
    k += size;
  }
  for (const auto& [start, size] : blocks) {
    const long rest = a.rows() - size;
    Eigen::MatrixXd outside = a.middleRows(start, size);
    outside.middleCols(start, size).setZero();
    if (rest > 0 && !outside.isZero(0.0)) return {};
  }
  return blocks;
}

}  // namespace

LinearPartRk4::LinearPartRk4(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                             const Eigen::MatrixXd& rows, double h, LinearPartMethod method)
    : g_(g), rows_(rows), h_(h), method_(method) {
  RAILOPT_CHECK(a.rows() == a.cols() && g.rows() == a.rows() && rows.cols() == a.rows() && h > 0.0,
                "linear part: square A, G and S with its rows and columns, h > 0");
  for (const auto& [start, size] : DiagonalBlocks(a)) {
    Block b;
    b.start = start;
    b.size = size;
    const Eigen::MatrixXd block = a.block(start, start, size, size);
    const Eigen::MatrixXd e = (block * (0.5 * h)).exp();
    b.op[kHalfStep].topLeftCorner(size, size) = e;
    b.op[kFullStep].topLeftCorner(size, size) = e * e;
    b.op[kMatrix].topLeftCorner(size, size) = block;
    blocks_.push_back(b);
  }
  if (blocks_.empty()) {
    dense_[kHalfStep] = (a * (0.5 * h)).exp();
    dense_[kFullStep] = dense_[kHalfStep] * dense_[kHalfStep];
    dense_[kMatrix] = a;
  }
  // The output-space operators of Lawson's stages (linear_part_rk4.h), from
  // the same E and E^2 as the step applies.
  const long n = a.rows(), k = rows.rows(), r = g.cols();
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd e = ApplyToColumns(kHalfStep, identity);
  const Eigen::MatrixXd e2 = ApplyToColumns(kFullStep, identity);
  const Eigen::MatrixXd eg = ApplyToColumns(kHalfStep, g);
  stacked_rows_.resize(3 * k, n);
  stacked_rows_ << rows, rows * e, rows * e2;
  rows_eg_ = rows * eg;
  rows_g_ = rows * g;
  step_inputs_.resize(n, 3 * r);
  step_inputs_ << (h / 6.0) * ApplyToColumns(kFullStep, g), (h / 3.0) * eg, (h / 6.0) * g;
}

Eigen::MatrixXd LinearPartRk4::ApplyToColumns(Operator op, const Eigen::MatrixXd& x) const {
  Eigen::MatrixXd out(x.rows(), x.cols());
  Eigen::VectorXd column(x.rows()), result(x.rows());
  for (long j = 0; j < x.cols(); ++j) {
    column = x.col(j);
    Apply(op, column, &result);
    out.col(j) = result;
  }
  return out;
}

}  // namespace railopt::ode
