#include "ambsynth/linalg/lyapunov.h"

#include <fmt/format.h>
#include <lapacke.h>

#include <stdexcept>
#include <vector>

namespace ambsynth {

Eigen::MatrixXd SolveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const lapack_int n = static_cast<lapack_int>(A.rows());
  if (A.cols() != n || Q.rows() != n || Q.cols() != n)
    throw std::invalid_argument("SolveLyapunov: A and Q must be square and of one size");
  if (n == 0) return Eigen::MatrixXd(0, 0);
  // Scale first (dgebal, diagonal similarity D^-1 A D, no permutation): an FE
  // loop's entries span 1e15 while its eigenvalues that matter are ~0.1, and
  // dtrsyl perturbs sums of eigenvalues below eps max|T|. With P = D Pb D:
  //   Ab Pb + Pb Ab^T + D^-1 Q D^-1 = 0.
  Eigen::MatrixXd T = A, U(n, n);
  Eigen::VectorXd d(n);
  lapack_int ilo = 0, ihi = 0;
  lapack_int info0 = LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', n, T.data(), n, &ilo, &ihi, d.data());
  if (info0 != 0)
    throw std::runtime_error(fmt::format("SolveLyapunov: dgebal failed (info {})", info0));
  const Eigen::VectorXd di = d.cwiseInverse();
  std::vector<double> wr(n), wi(n);
  lapack_int sdim = 0;
  lapack_int info = LAPACKE_dgees(LAPACK_COL_MAJOR, 'V', 'N', nullptr, n, T.data(), n, &sdim,
                                  wr.data(), wi.data(), U.data(), n);
  if (info != 0)
    throw std::runtime_error(fmt::format("SolveLyapunov: dgees failed (info {})", info));
  Eigen::MatrixXd C = -(U.transpose() * (di.asDiagonal() * Q * di.asDiagonal()) * U);
  double scale = 1.0;
  info = LAPACKE_dtrsyl(LAPACK_COL_MAJOR, 'N', 'T', 1, n, n, T.data(), n, T.data(), n, C.data(), n,
                        &scale);
  if (info < 0)
    throw std::runtime_error(fmt::format("SolveLyapunov: dtrsyl failed (info {})", info));
  if (info == 1 || scale < 1.0)
    throw std::runtime_error(fmt::format(
        "SolveLyapunov: eigenvalues of A (nearly) sum to zero; the equation is singular (dtrsyl "
        "info {}, scale {:.3g})",
        info, scale));
  Eigen::MatrixXd X = d.asDiagonal() * (U * C * U.transpose()) * d.asDiagonal();
  return 0.5 * (X + X.transpose());
}

}  // namespace ambsynth
