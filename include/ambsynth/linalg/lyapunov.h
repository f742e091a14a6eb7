// Continuous Lyapunov equations A X + X A^T + Q = 0 (the controllability and
// observability Gramians of balanced truncation, control/model_reduction.h)
// by Bartels-Stewart: the real Schur form A = U T U^T (LAPACK dgees), then
// T Y + Y T^T = -U^T Q U by dtrsyl, X = U Y U^T. The solution exists and is
// unique when no two eigenvalues of A sum to zero (A stable: always).
#pragma once

#include <Eigen/Dense>

namespace ambsynth {

/// X with A X + X A^T + Q = 0 (Q symmetric; X symmetric). Throws
/// std::runtime_error when LAPACK fails or the equation is (nearly) singular
/// (dtrsyl's scale below 1: eigenvalues of A summing to about zero).
Eigen::MatrixXd SolveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

}  // namespace ambsynth
