// Dense continuous-time state-space systems for controller blocks.
//
//   x' = A x + B u,   y = C x + D u,   G(s) = C (s I - A)^-1 B + D.
//
// A StateSpace is an immutable value; the combinators return new values.
// Controller blocks are small (a few states each), so dense matrices are right
// here; the closed loop (system/closed_loop.h) is sparse.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

namespace ambsynth {

struct StateSpace {
  Eigen::MatrixXd A, B, C, D;

  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(D.cols()); }
  int outputs() const { return static_cast<int>(D.rows()); }

  /// G(s) (outputs x inputs), by a dense LU solve of (s I - A); at a pole of
  /// the system the result is not finite (inf/NaN), not an error.
  Eigen::MatrixXcd Response(std::complex<double> s) const;
  /// SISO shorthand: G(s)(0, 0).
  std::complex<double> Siso(std::complex<double> s) const { return Response(s)(0, 0); }
};

/// Static gain k (no states), 1 x 1.
StateSpace StaticGain(double k);

/// Series connection: u -> first -> second -> y, i.e. G = G_second G_first.
StateSpace Series(const StateSpace& first, const StateSpace& second);

/// Parallel connection with summed outputs: G = G_a + G_b (same input/output sizes).
StateSpace Parallel(const StateSpace& a, const StateSpace& b);

}  // namespace ambsynth
