#include "ambsynth/linalg/dense_eigen.h"

#include <lapacke.h>

#include <complex>
#include <vector>

namespace ambsynth {

namespace {
// LAPACK's real storage of complex eigenvectors: a conjugate pair as (re, im)
// in columns j, j+1. Columns normalised to unit 2-norm.
Eigen::MatrixXcd UnpackVectors(const Eigen::MatrixXd& v, const std::vector<double>& wi) {
  const Eigen::Index n = v.rows();
  Eigen::MatrixXcd out(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    if (wi[j] == 0.0) {
      out.col(j) = v.col(j).cast<std::complex<double>>();
    } else if (j + 1 < n) {
      for (Eigen::Index i = 0; i < n; ++i) {
        out(i, j) = {v(i, j), v(i, j + 1)};
        out(i, j + 1) = {v(i, j), -v(i, j + 1)};
      }
      ++j;
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const double nrm = out.col(j).norm();
    if (nrm > 0) out.col(j) /= nrm;
  }
  return out;
}
}  // namespace

GeneralEigenResult GeneralEigen(const Eigen::MatrixXd& A_in, bool want_vectors, bool want_left) {
  GeneralEigenResult r;
  const lapack_int n = static_cast<lapack_int>(A_in.rows());
  Eigen::MatrixXd A = A_in;  // column-major copy, overwritten
  std::vector<double> wr(n), wi(n), scale(n), rconde(n), rcondv(n);
  Eigen::MatrixXd vr(n, want_vectors ? n : 1);
  Eigen::MatrixXd vl(n, want_left ? n : 1);
  lapack_int ilo = 0, ihi = 0;
  double abnrm = 0.0;
  r.info = LAPACKE_dgeevx(LAPACK_COL_MAJOR, 'B', want_left ? 'V' : 'N', want_vectors ? 'V' : 'N',
                          'N', n, A.data(), n, wr.data(), wi.data(), vl.data(), n, vr.data(), n,
                          &ilo, &ihi, scale.data(), &abnrm, rconde.data(), rcondv.data());
  r.values.resize(n);
  for (lapack_int i = 0; i < n; ++i) r.values(i) = {wr[i], wi[i]};
  if (r.info != 0) return r;
  if (want_vectors) r.vectors = UnpackVectors(vr, wi);
  if (want_left) r.left_vectors = UnpackVectors(vl, wi);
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
