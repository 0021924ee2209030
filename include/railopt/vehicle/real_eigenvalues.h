// Eigenvalues only (no eigenvectors) of a small dense real matrix, for the
// stability checks and the critical-speed search, where the spectral abscissa
// is all that is needed and Eigen's EigenSolver spends about half its time
// updating parts of the Schur form that do not affect the eigenvalues.
//
// Algorithm (textbook, EISPACK balanc/elmhes/hqr): diagonal balancing by powers
// of two (exact similarity), reduction to upper Hessenberg form by Gaussian
// elimination with partial pivoting, and the Francis double-shift QR iteration
// applied to the active (undeflated) block only.
#pragma once

#include <Eigen/Dense>

namespace railopt::vehicle {

// Eigenvalues of the square matrix *a (overwritten: it is balanced and
// reduced in place), in no particular order. Returns false when the QR
// iteration does not converge (then *eigenvalues is unspecified); callers fall
// back to Eigen::EigenSolver.
bool RealEigenvalues(Eigen::MatrixXd* a, Eigen::VectorXcd* eigenvalues);

// Balances *a in place by exact power-of-two scaling (Parlett-Reinsch):
// *a becomes diag(d)^-1 A diag(d) with rows and columns of comparable norms;
// returns d. Used before eigenvector computations, whose conditioning
// otherwise reflects the units of the states (in, in/s, lbf).
Eigen::VectorXd BalanceInPlace(Eigen::MatrixXd* a);

// Real eigendecomposition A P = P D with real pseudo-eigenvectors P and D block
// diagonal: D(k, k) = lambda for a real eigenvalue; for a complex pair
// re +- j im the 2x2 block [re im; -im re] (im > 0) with the columns
// [Re v, Im v] of P, v the eigenvector of re + j im: the form of
// Eigen::EigenSolver::pseudoEigenvectors(), each pair of unit norm.
//
// Algorithm (EISPACK hqr2 with LAPACK's safeguards): Householder reduction to
// Hessenberg form with its orthogonal Q (Eigen), Francis double-shift QR to the
// real Schur form T = Z^T A Z accumulating Z, eigenvectors of T by complex
// back-substitution (a near-singular pivot replaced by eps |T|, as dtrevc),
// P = Z X. About half the time of Eigen::EigenSolver at n ~ 32, whose Francis
// step applies its 3-element reflectors through general block expressions: this
// runs once in every vehicle evaluation. Returns false when the QR iteration
// does not converge (callers fall back to Eigen::EigenSolver). Balance first
// (BalanceInPlace) for well-scaled eigenvectors.
bool RealPseudoEigen(const Eigen::MatrixXd& a, Eigen::MatrixXd* p, Eigen::MatrixXd* d);

// Largest real part of the eigenvalues of `a` (1/s): the fast path above,
// Eigen::EigenSolver when it fails to converge, +infinity when both fail.
double FastSpectralAbscissa(const Eigen::MatrixXd& a);
// The eigenvalues of `a`: RealEigenvalues' when it converges to finite values,
// else Eigen::EigenSolver's (false when that fails too).
bool EigenvaluesOf(const Eigen::MatrixXd& a, Eigen::VectorXcd* eigenvalues);

}  // namespace railopt::vehicle
