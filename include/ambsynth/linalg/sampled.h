// Zero-order-hold discretisation of a continuous plant with an input delay.
//
// For x' = A x + B u(t - delay) with u piecewise constant, u(t) = u[k] on [kT, (k+1)T), and
// delay = d T + tau', d = whole_delay >= 0, 0 <= tau' < T, the state at the sampling instants
// obeys exactly
//
//   x[k+1] = Phi x[k] + Gamma0 u[k-d] + Gamma1 u[k-d-1],
//   Phi    = e^{A T},
//   Gamma0 = int_0^{T - tau'} e^{A s} ds B,
//   Gamma1 = e^{A (T - tau')} int_0^{tau'} e^{A s} ds B
//
// (Astrom & Wittenmark, Computer-Controlled Systems, 3rd ed., sec. 2.3). Without a fractional
// delay (tau' = 0) Gamma1 = 0 and Gamma0 is the usual ZOH input matrix. A tau' within 1e-12 T of
// T is taken as the next whole sample (d + 1, tau' = 0), which changes the result by O(1e-12).
//
// The integrals come out exactly (no quadrature, A may be singular, e.g. a rigid mass) from the
// exponential of the augmented matrix (Van Loan 1978):
//
//   exp([[A, B], [0, 0]] t) = [[e^{A t}, int_0^t e^{A s} ds B], [0, I]],
//
// with B scaled to the norm of A (at least 1 / T) inside the exponential (the result is linear in
// B) so the input columns do not drive the scaling. Exponentials: Eigen's MatrixFunctions (scaling
// and squaring with the [13/13] Pade approximant, Higham 2005), backward error of the order of the
// unit roundoff for any norm; the forward error is that times the exponential's condition
// number: for ||A|| T up to ~10, n ~ 350 and stable or mildly unstable A a relative error (in
// norm) of ~1e-13 or better (tested: a 350-state system with ||A|| T = 9.5 to 1e-12, measured
// 1e-14; closed forms to 1e-15; a 6-state system against a fine RK4 integration to 1e-9). Cost:
// one (two with tau' > 0) dense exponentials of order n + m, ~0.3 s at n = 350.
#pragma once

#include <Eigen/Dense>

namespace ambsynth {

struct ZohDiscretization {
  Eigen::MatrixXd Phi;     ///< n x n
  Eigen::MatrixXd Gamma0;  ///< n x m, acts on u[k - whole_delay]
  Eigen::MatrixXd Gamma1;  ///< n x m, acts on u[k - whole_delay - 1]; zero without tau'
  int whole_delay = 0;     ///< d = floor(delay / T)
  double T = 0.0;          ///< sample period, s
};

/// The discretisation above of x' = A x + B u(t - delay) at sample period T (s), delay >= 0 (s).
/// Throws std::invalid_argument("A: ...", "B: ...", "T: ...", "delay: ...") for a non-square A,
/// B with a row count other than A's, T not positive and finite, a delay negative or not finite
/// (or so long that floor(delay / T) overflows an int), and non-finite entries of A or B.
ZohDiscretization DiscretizeZoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T,
                                double delay);

}  // namespace ambsynth
