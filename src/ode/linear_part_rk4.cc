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

LinearPartRk4::LinearPartRk4(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, double h,
                             LinearPartMethod method)
    : g_(g), h_(h), method_(method) {
  RAILOPT_CHECK(a.rows() == a.cols() && g.rows() == a.rows() && h > 0.0,
                "linear part: square A, G with its rows, h > 0");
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
  if (!blocks_.empty()) return;
  dense_[kHalfStep] = (a * (0.5 * h)).exp();
  dense_[kFullStep] = dense_[kHalfStep] * dense_[kHalfStep];
  dense_[kMatrix] = a;
}

}  // namespace railopt::ode
