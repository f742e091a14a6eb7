#include "ambsynth/linalg/dense_eigen.h"

#include <lapacke.h>

#include <complex>
#include <vector>

namespace ambsynth {

GeneralEigenResult GeneralEigen(const Eigen::MatrixXd& A_in, bool want_vectors) {
  GeneralEigenResult r;
  const lapack_int n = static_cast<lapack_int>(A_in.rows());
  Eigen::MatrixXd A = A_in;  // column-major copy, overwritten
  std::vector<double> wr(n), wi(n), scale(n), rconde(n), rcondv(n);
  Eigen::MatrixXd vr(n, want_vectors ? n : 1);
  double vl_dummy = 0.0;
  lapack_int ilo = 0, ihi = 0;
  double abnrm = 0.0;
  r.info = LAPACKE_dgeevx(LAPACK_COL_MAJOR, 'B', 'N', want_vectors ? 'V' : 'N', 'N', n, A.data(), n,
                          wr.data(), wi.data(), &vl_dummy, 1, vr.data(), n, &ilo, &ihi,
                          scale.data(), &abnrm, rconde.data(), rcondv.data());
  r.values.resize(n);
  for (lapack_int i = 0; i < n; ++i) r.values(i) = {wr[i], wi[i]};
  if (!want_vectors || r.info != 0) return r;
  r.vectors.resize(n, n);
  for (lapack_int j = 0; j < n; ++j) {
    if (wi[j] == 0.0) {
      r.vectors.col(j) = vr.col(j).cast<std::complex<double>>();
    } else if (j + 1 < n) {
      // Conjugate pair stored as (re, im) in columns j, j+1.
      for (lapack_int i = 0; i < n; ++i) {
        r.vectors(i, j) = {vr(i, j), vr(i, j + 1)};
        r.vectors(i, j + 1) = {vr(i, j), -vr(i, j + 1)};
      }
      ++j;
    }
  }
  for (lapack_int j = 0; j < n; ++j) {
    double nrm = r.vectors.col(j).norm();
    if (nrm > 0) r.vectors.col(j) /= nrm;
  }
  return r;
}

SymmetricEigenResult SymmetricGeneralizedEigen(const Eigen::MatrixXd& A_in,
                                               const Eigen::MatrixXd& B_in) {
  SymmetricEigenResult r;
  const lapack_int n = static_cast<lapack_int>(A_in.rows());
  Eigen::MatrixXd A = A_in, B = B_in;
  r.values.resize(n);
  r.info =
      LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'V', 'L', n, A.data(), n, B.data(), n, r.values.data());
  r.vectors = std::move(A);
  return r;
}

HermitianEigenResult HermitianEigen(const Eigen::MatrixXcd& A_in) {
  HermitianEigenResult r;
  const lapack_int n = static_cast<lapack_int>(A_in.rows());
  Eigen::MatrixXcd A = A_in;
  r.values.resize(n);
  r.info = LAPACKE_zheevd(LAPACK_COL_MAJOR, 'V', 'L', n,
                          reinterpret_cast<lapack_complex_double*>(A.data()), n, r.values.data());
  r.vectors = std::move(A);
  return r;
}

}  // namespace ambsynth
