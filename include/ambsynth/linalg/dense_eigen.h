// Dense eigen-solvers on LAPACK (LAPACKE + OpenBLAS).
//
// Eigen's own EigenSolver does not balance and is not used for anything but
// tiny matrices. Nonsymmetric problems go to dgeevx with balancing (permute
// and scale); symmetric-definite generalised problems to dsygvd.
#pragma once

#include <Eigen/Dense>
#include <string>

namespace ambsynth {

struct GeneralEigenResult {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;       ///< right eigenvectors, columns, unit 2-norm
  Eigen::MatrixXcd left_vectors;  ///< left eigenvectors u^H A = lambda u^H (when asked)
  int info = 0;                   ///< LAPACK info; nonzero means failure
};

/// Eigenvalues and right (and optionally left) eigenvectors of a real
/// nonsymmetric matrix (dgeevx, balanc = 'B').
GeneralEigenResult GeneralEigen(const Eigen::MatrixXd& A, bool want_vectors = true,
                                bool want_left = false);

struct SymmetricEigenResult {
  Eigen::VectorXd values;   ///< ascending
  Eigen::MatrixXd vectors;  ///< B-orthonormal columns: V^T B V = I
  int info = 0;
};

/// A v = lambda B v with A symmetric and B symmetric positive definite (dsygvd).
SymmetricEigenResult SymmetricGeneralizedEigen(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

/// Eigen-decomposition of a complex Hermitian matrix (zheevd), ascending.
struct HermitianEigenResult {
  Eigen::VectorXd values;
  Eigen::MatrixXcd vectors;
  int info = 0;
};
HermitianEigenResult HermitianEigen(const Eigen::MatrixXcd& A);

}  // namespace ambsynth
