#include <railopt/vehicle/real_eigenvalues.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <utility>

#include <railopt/core/error.h>

namespace railopt::vehicle {
namespace {

double Sign(double magnitude, double sign_of) {
  return sign_of >= 0.0 ? std::abs(magnitude) : -std::abs(magnitude);
}

// Scales rows and columns by powers of two (no rounding) until every row and
// column with the same index have comparable 1-norms (Parlett-Reinsch).
// Returns the scaling d: the result is diag(d)^-1 A diag(d).
Eigen::VectorXd Balance(Eigen::MatrixXd* a) {
  const Eigen::Index n = a->rows();
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(n);
  constexpr double kRadix = 2.0;
  bool done = false;
  while (!done) {
    done = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs((*a)(j, i));
        r += std::abs((*a)(i, j));
      }
      if (c == 0.0 || r == 0.0) continue;
      const double s = c + r;
      double g = r / kRadix, f = 1.0;
      while (c < g) {
        f *= kRadix;
        c *= kRadix * kRadix;
      }
      g = r * kRadix;
      while (c > g) {
        f /= kRadix;
        c /= kRadix * kRadix;
      }
      if ((c + r) / f < 0.95 * s) {
        done = false;
        a->row(i) /= f;
        a->col(i) *= f;
        scale(i) *= f;
      }
    }
  }
  return scale;
}

// Upper Hessenberg form by stabilized elementary similarity transformations.
void Hessenberg(Eigen::MatrixXd* a_ptr) {
  Eigen::MatrixXd& a = *a_ptr;
  const Eigen::Index n = a.rows();
  for (Eigen::Index m = 1; m + 1 < n; ++m) {
    double x = 0.0;
    Eigen::Index piv = m;
    for (Eigen::Index j = m; j < n; ++j) {
      if (std::abs(a(j, m - 1)) > std::abs(x)) {
        x = a(j, m - 1);
        piv = j;
      }
    }
    if (piv != m) {
      for (Eigen::Index j = m - 1; j < n; ++j) std::swap(a(piv, j), a(m, j));
      a.col(piv).swap(a.col(m));
    }
    if (x == 0.0) continue;
    for (Eigen::Index i = m + 1; i < n; ++i) {
      double y = a(i, m - 1);
      if (y == 0.0) continue;
      y /= x;
      a(i, m - 1) = 0.0;
      for (Eigen::Index j = m; j < n; ++j) a(i, j) -= y * a(m, j);
      a.col(m) += y * a.col(i);
    }
  }
}

// Columns k..k+2 (k..k+1 unless `three`), rows [first, last], times the
// double-shift step's reflector (hqr's x, y, z, q, r form).
void ApplyReflectorToColumns(Eigen::MatrixXd* a, Eigen::Index k, bool three, Eigen::Index first,
                             Eigen::Index last, double x, double y, double z, double q, double r) {
  double* c0 = &(*a)(0, k);
  double* c1 = &(*a)(0, k + 1);
  double* c2 = three ? &(*a)(0, k + 2) : nullptr;
  for (Eigen::Index i = first; i <= last; ++i) {
    double u = x * c0[i] + y * c1[i];
    if (three) {
      u += z * c2[i];
      c2[i] -= u * r;
    }
    c1[i] -= u * q;
    c0[i] -= u;
  }
}

// The Schur form's real pair in rows/columns nn-1, nn: the rotation that makes
// the 2x2 block upper triangular, applied to T (full width) and Z (hqr2).
void RotateRealPair(Eigen::Index nn, double z, Eigen::MatrixXd* t, Eigen::MatrixXd* zz) {
  Eigen::MatrixXd& a = *t;
  const Eigen::Index n = a.rows();
  const double x = a(nn, nn - 1);
  const double s = std::abs(x) + std::abs(z);
  double p = x / s, q = z / s;
  const double r = std::sqrt(p * p + q * q);
  p /= r;
  q /= r;
  for (Eigen::Index j = nn - 1; j < n; ++j) {
    const double u = a(nn - 1, j);
    a(nn - 1, j) = q * u + p * a(nn, j);
    a(nn, j) = q * a(nn, j) - p * u;
  }
  for (Eigen::Index i = 0; i <= nn; ++i) {
    const double u = a(i, nn - 1);
    a(i, nn - 1) = q * u + p * a(i, nn);
    a(i, nn) = q * a(i, nn) - p * u;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const double u = (*zz)(i, nn - 1);
    (*zz)(i, nn - 1) = q * u + p * (*zz)(i, nn);
    (*zz)(i, nn) = q * (*zz)(i, nn) - p * u;
  }
  a(nn, nn - 1) = 0.0;
}

// One Francis double-shift sweep over the active block [l, nn] of the
// Hessenberg *h_ptr, with shifts given by x, y and w (EISPACK hqr, after the
// shift computation); the transformations are accumulated into *z_ptr when it
// is given (Schur form: full width, as in FrancisQr).
void DoubleShiftSweep(Eigen::MatrixXd* h_ptr, Eigen::MatrixXd* z_ptr, Eigen::Index l,
                      Eigen::Index nn, double x, double y, double w) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  Eigen::MatrixXd& a = *h_ptr;
  const bool schur = z_ptr != nullptr;
  const Eigen::Index n = a.rows();
  // Look for two consecutive small subdiagonal elements.
  Eigen::Index m = nn - 2;
  double p = 0.0, q = 0.0, r = 0.0, z = 0.0;
  for (; m >= l; --m) {
    z = a(m, m);
    r = x - z;
    double s = y - z;
    p = (r * s - w) / a(m + 1, m) + a(m, m + 1);
    q = a(m + 1, m + 1) - z - r - s;
    r = a(m + 2, m + 1);
    s = std::abs(p) + std::abs(q) + std::abs(r);
    p /= s;
    q /= s;
    r /= s;
    if (m == l) break;
    const double u = std::abs(a(m, m - 1)) * (std::abs(q) + std::abs(r));
    const double v =
        std::abs(p) * (std::abs(a(m - 1, m - 1)) + std::abs(z) + std::abs(a(m + 1, m + 1)));
    if (u <= kEps * v) break;
  }
  for (Eigen::Index i = m + 2; i <= nn; ++i) {
    a(i, i - 2) = 0.0;
    if (i != m + 2) a(i, i - 3) = 0.0;
  }
  const Eigen::Index last_column = schur ? n - 1 : nn;
  const Eigen::Index first_row = schur ? 0 : l;
  for (Eigen::Index k = m; k <= nn - 1; ++k) {
    if (k != m) {
      p = a(k, k - 1);
      q = a(k + 1, k - 1);
      r = (k + 1 != nn) ? a(k + 2, k - 1) : 0.0;
      x = std::abs(p) + std::abs(q) + std::abs(r);
      if (x != 0.0) {
        p /= x;
        q /= x;
        r /= x;
      }
    }
    const double s = Sign(std::sqrt(p * p + q * q + r * r), p);
    if (s == 0.0) continue;
    if (k == m) {
      if (l != m) a(k, k - 1) = -a(k, k - 1);
    } else {
      a(k, k - 1) = -s * x;
    }
    p += s;
    x = p / s;
    y = q / s;
    z = r / s;
    q /= p;
    r /= p;
    const bool three = k + 1 != nn;
    for (Eigen::Index j = k; j <= last_column; ++j) {  // rows k..k+2
      double u = a(k, j) + q * a(k + 1, j);
      if (three) {
        u += r * a(k + 2, j);
        a(k + 2, j) -= u * z;
      }
      a(k + 1, j) -= u * y;
      a(k, j) -= u * x;
    }
    // Columns k..k+2 of A (rows first_row..min(nn, k+3)) and of Z.
    const Eigen::Index mmin = nn < k + 3 ? nn : k + 3;
    ApplyReflectorToColumns(&a, k, three, first_row, mmin, x, y, z, q, r);
    if (schur) ApplyReflectorToColumns(z_ptr, k, three, 0, n - 1, x, y, z, q, r);
  }
}

// Francis double-shift QR on the upper Hessenberg *h_ptr (EISPACK hqr/hqr2).
// Without `z_ptr` (eigenvalues only, into *out): every transformation is
// applied to the active block [l, nn] alone. With it (Schur form): the row
// transformations run over the full width and the column ones from row 0, and
// they are accumulated into *z_ptr, so that *h_ptr ends as T with A = Z T Z^T
// (2x2 blocks of real pairs split by a rotation, complex pairs left as 2x2
// blocks; entries below the subdiagonal are left stale, to be ignored).
bool FrancisQr(Eigen::MatrixXd* h_ptr, Eigen::MatrixXd* z_ptr, Eigen::VectorXcd* out) {
  Eigen::MatrixXd& a = *h_ptr;
  const bool schur = z_ptr != nullptr;
  const Eigen::Index n = a.rows();
  if (out != nullptr) out->resize(n);
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  constexpr int kMaxIterations = 60;  // per eigenvalue (EISPACK uses 30)
  double anorm = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = std::max<Eigen::Index>(i - 1, 0); j < n; ++j) anorm += std::abs(a(i, j));
  Eigen::Index nn = n - 1;
  double t = 0.0;  // accumulated exceptional shifts
  while (nn >= 0) {
    int its = 0;
    Eigen::Index l = 0;
    do {
      // Look for a single small subdiagonal element.
      for (l = nn; l > 0; --l) {
        double s = std::abs(a(l - 1, l - 1)) + std::abs(a(l, l));
        if (s == 0.0) s = anorm;
        if (std::abs(a(l, l - 1)) <= kEps * s) {
          a(l, l - 1) = 0.0;
          break;
        }
      }
      double x = a(nn, nn);
      if (l == nn) {  // one root
        if (out != nullptr) (*out)(nn) = {x + t, 0.0};
        if (schur) a(nn, nn) = x + t;
        --nn;
      } else {
        double y = a(nn - 1, nn - 1);
        double w = a(nn, nn - 1) * a(nn - 1, nn);
        if (l == nn - 1) {  // two roots
          double p = 0.5 * (y - x);
          double q = p * p + w;
          double z = std::sqrt(std::abs(q));
          x += t;
          if (schur) {
            a(nn, nn) = x;
            a(nn - 1, nn - 1) = y + t;
          }
          if (q >= 0.0) {  // real pair
            z = p + Sign(z, p);
            if (out != nullptr) {
              (*out)(nn - 1) = {x + z, 0.0};
              (*out)(nn) = {z != 0.0 ? x - w / z : x + z, 0.0};
            }
            if (schur) RotateRealPair(nn, z, &a, z_ptr);
          } else if (out != nullptr) {  // complex pair
            (*out)(nn - 1) = {x + p, z};
            (*out)(nn) = {x + p, -z};
          }
          nn -= 2;
        } else {  // no root yet: one double-shift step
          if (its == kMaxIterations) return false;
          if (its == 10 || its == 20 || its == 40) {  // exceptional shift
            t += x;
            for (Eigen::Index i = 0; i <= nn; ++i) a(i, i) -= x;
            const double s = std::abs(a(nn, nn - 1)) + std::abs(a(nn - 1, nn - 2));
            y = x = 0.75 * s;
            w = -0.4375 * s * s;
          }
          ++its;
          DoubleShiftSweep(&a, z_ptr, l, nn, x, y, w);
        }
      }
    } while (l < nn - 1);
  }
  return true;
}

using SchurCx = std::complex<double>;

// |re| + |im| (no hypot on this path) as the size of a component or pivot.
double ComponentSize(SchurCx v) { return std::abs(v.real()) + std::abs(v.imag()); }

// A pivot no smaller than `small`.
SchurCx GuardPivot(SchurCx v, double small) {
  return ComponentSize(v) < small ? SchurCx(small, 0.0) : v;
}

// num / den written out: std::complex division guards inf/nan through a
// library call, once per component here.
SchurCx DivideWrittenOut(SchurCx num, SchurCx den) {
  const double inv = 1.0 / (den.real() * den.real() + den.imag() * den.imag());
  return SchurCx((num.real() * den.real() + num.imag() * den.imag()) * inv,
                 (num.imag() * den.real() - num.real() * den.imag()) * inv);
}

// The eigenvector's components in its own block: 1 for a 1x1 block at
// `last`, else a null vector of the 2x2 block [a b; c d] - lambda I.
void OwnBlockComponents(const Eigen::MatrixXd& t, Eigen::Index first, Eigen::Index last,
                        SchurCx lambda, Eigen::VectorXcd* x) {
  if (first == last) {
    (*x)(last) = 1.0;
    return;
  }
  const SchurCx a = t(first, first) - lambda, b = t(first, last);
  const SchurCx c = t(last, first), d = t(last, last) - lambda;
  if (std::abs(b) + std::abs(a) >= std::abs(c) + std::abs(d)) {
    (*x)(first) = b;
    (*x)(last) = -a;
  } else {
    (*x)(first) = -d;
    (*x)(last) = c;
  }
}

// Rows i-1, i of the back-substitution, through the 2x2 diagonal block
// there: (T_block - lambda I) [y0; y1] = r. Gaussian elimination with complete
// pivoting (as LAPACK's dlaln2): a block whose eigenvalues are close to lambda
// (the front and rear truck modes) makes the system nearly singular, and
// Cramer's rule would lose the backward stability there.
void SolveShiftedBlock(const Eigen::MatrixXd& t, Eigen::Index i, SchurCx lambda, double small,
                       SchurCx r[2], SchurCx* y_first, SchurCx* y_second) {
  SchurCx m[2][2] = {{t(i - 1, i - 1) - lambda, t(i - 1, i)}, {t(i, i - 1), t(i, i) - lambda}};
  int pr = 0, pc = 0;
  double best = -1.0;
  for (int u = 0; u < 2; ++u)
    for (int v = 0; v < 2; ++v) {
      const double size = ComponentSize(m[u][v]);
      if (size > best) {
        best = size;
        pr = u;
        pc = v;
      }
    }
  if (pr == 1) {
    std::swap(m[0], m[1]);
    std::swap(r[0], r[1]);
  }
  if (pc == 1) {
    std::swap(m[0][0], m[0][1]);
    std::swap(m[1][0], m[1][1]);
  }
  const SchurCx pivot = GuardPivot(m[0][0], small);
  const SchurCx l = DivideWrittenOut(m[1][0], pivot);
  const SchurCx u22 = GuardPivot(m[1][1] - l * m[0][1], small);
  const SchurCx y1 = DivideWrittenOut(r[1] - l * r[0], u22);
  const SchurCx y0 = DivideWrittenOut(r[0] - m[0][1] * y1, pivot);
  *y_first = pc == 1 ? y1 : y0;
  *y_second = pc == 1 ? y0 : y1;
}

// Eigenvector of the quasi-triangular T for its eigenvalue lambda whose block
// ends at row `last` (a 1x1 block at `last`, or the 2x2 block last-1..last),
// by back-substitution: x(j) = 0 below the block.
void SchurEigenvector(const Eigen::MatrixXd& t, Eigen::Index first, Eigen::Index last,
                      SchurCx lambda, double small, Eigen::VectorXcd* x_ptr) {
  Eigen::VectorXcd& x = *x_ptr;
  x.setZero();
  double big = 1.0;  // bound on the |re| + |im| of the components so far
  OwnBlockComponents(t, first, last, lambda, &x);
  for (Eigen::Index i = first - 1; i >= 0;) {
    const bool pair = i > 0 && t(i, i - 1) != 0.0;
    if (!pair) {
      SchurCx sum = 0.0;
      for (Eigen::Index j = i + 1; j <= last; ++j) sum += t(i, j) * x(j);
      x(i) = DivideWrittenOut(-sum, GuardPivot(t(i, i) - lambda, small));
      big = std::max(big, ComponentSize(x(i)));
      --i;
    } else {  // 2x2 diagonal block rows i-1, i
      SchurCx s0 = 0.0, s1 = 0.0;
      for (Eigen::Index j = i + 1; j <= last; ++j) {
        s0 += t(i - 1, j) * x(j);
        s1 += t(i, j) * x(j);
      }
      SchurCx r[2] = {-s0, -s1};
      SolveShiftedBlock(t, i, lambda, small, r, &x(i - 1), &x(i));
      big = std::max({big, ComponentSize(x(i - 1)), ComponentSize(x(i))});
      i -= 2;
    }
    // Rescale if the components grow (near-equal eigenvalues): keeps them finite.
    if (big > 1e100) {
      x /= big;
      big = 1.0;
    }
  }
}

}  // namespace

Eigen::VectorXd BalanceInPlace(Eigen::MatrixXd* a) {
  RAILOPT_CHECK(a->rows() == a->cols(), "balancing needs a square matrix");
  return Balance(a);
}

bool RealEigenvalues(Eigen::MatrixXd* a, Eigen::VectorXcd* eigenvalues) {
  if (a->rows() != a->cols()) return false;
  if (a->rows() == 0) {
    eigenvalues->resize(0);
    return true;
  }
  if (!a->allFinite()) return false;
  Balance(a);
  Hessenberg(a);
  return FrancisQr(a, nullptr, eigenvalues);
}

bool RealPseudoEigen(const Eigen::MatrixXd& a, Eigen::MatrixXd* p, Eigen::MatrixXd* d) {
  const Eigen::Index n = a.rows();
  if (a.cols() != n || !a.allFinite()) return false;
  p->setZero(n, n);
  d->setZero(n, n);
  if (n == 0) return true;
  const Eigen::HessenbergDecomposition<Eigen::MatrixXd> hessenberg(a);
  Eigen::MatrixXd t = hessenberg.matrixH();
  Eigen::MatrixXd z = hessenberg.matrixQ();
  if (!FrancisQr(&t, &z, nullptr) || !t.allFinite()) return false;
  // Back-substitution pivots below eps |T| are replaced by it (LAPACK dtrevc's
  // smin): a defective or nearly defective T gives large but finite vectors,
  // and the caller's condition check on P decides.
  const double small = std::max(std::numeric_limits<double>::epsilon() * t.cwiseAbs().maxCoeff(),
                                std::numeric_limits<double>::min());
  Eigen::MatrixXd x_real = Eigen::MatrixXd::Zero(n, n);  // pseudo-eigenvectors of T
  Eigen::VectorXcd x(n);
  for (Eigen::Index k = 0; k < n;) {
    const bool pair = k + 1 < n && t(k + 1, k) != 0.0;
    if (!pair) {
      const double lambda = t(k, k);
      SchurEigenvector(t, k, k, lambda, small, &x);
      const double norm = x.real().norm();  // = |Z x|: Z is orthogonal
      x_real.col(k) = x.real() / norm;
      (*d)(k, k) = lambda;
      k += 1;
    } else {
      // Eigenvalues of the 2x2 block [a b; c d]: re +- j im.
      const double ta = t(k, k), tb = t(k, k + 1), tc = t(k + 1, k), td = t(k + 1, k + 1);
      const double re = 0.5 * (ta + td);
      const double disc = 0.25 * (ta - td) * (ta - td) + tb * tc;  // < 0
      const double im = std::sqrt(std::max(-disc, 0.0));
      SchurEigenvector(t, k, k + 1, {re, im}, small, &x);
      const double norm = x.norm();  // = |Z x|
      x_real.col(k) = x.real() / norm;
      x_real.col(k + 1) = x.imag() / norm;
      (*d)(k, k) = re;
      (*d)(k, k + 1) = im;
      (*d)(k + 1, k) = -im;
      (*d)(k + 1, k + 1) = re;
      k += 2;
    }
  }
  p->noalias() = z * x_real;
  return p->allFinite();
}

bool EigenvaluesOf(const Eigen::MatrixXd& a, Eigen::VectorXcd* eigenvalues) {
  Eigen::MatrixXd work = a;
  if (RealEigenvalues(&work, eigenvalues) && eigenvalues->allFinite()) return true;
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) return false;
  *eigenvalues = es.eigenvalues();
  return true;
}

double FastSpectralAbscissa(const Eigen::MatrixXd& a) {
  Eigen::VectorXcd lambda;
  if (!EigenvaluesOf(a, &lambda)) return std::numeric_limits<double>::infinity();
  return lambda.real().maxCoeff();
}

}  // namespace railopt::vehicle
