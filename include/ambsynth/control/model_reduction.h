// Model reduction of a state-space system and its check (the `000` seed's
// sec. 5.1: the 324-state see-saw beam reduced to 10 states, checked by the
// maximum singular value of the full and reduced frequency responses).
//
// Modal truncation. A = R Lambda R^-1 (dgeevx, balanced); the system is the
// sum of its modal terms (C r_k)(l_k B) / (s - lambda_k), l_k the rows of
// R^-1. Kept: the modes of lowest |lambda| first (the seed's choice, the
// beam's first modes), or by dominance, the largest peak of the term on the
// j w axis, |C r_k| |l_k B| / |Re lambda_k|; either way modes the inputs do
// not reach or the outputs do not see (|C r_k| |l_k B| below 1e-12 of the
// largest) come last. A complex pair is kept whole, in
// real coordinates a = Re(l x), b = Im(l x), x = 2 Re(r) a - 2 Im(r) b:
//   [a; b]' = [sigma -omega; omega sigma] [a; b] + [Re(l B); Im(l B)] u,
//   lambda = sigma + j omega;
// a real mode: a = l x, x = r a. With `match_dc` the removed terms' DC
// value is added to D (D_r = D - sum_removed (C r_k)(l_k B) / lambda_k), so
// that the static gains agree; otherwise D_r = D.
//
// Balanced truncation (stable systems). The Gramians (linalg/lyapunov.h)
//   A P + P A^T + B B^T = 0,   A^T Q + Q A + C^T C = 0,
// their square roots P = Lc Lc^T, Q = Lo Lo^T (symmetric eigen-decomposition,
// rounding below zero clipped), the SVD Lo^T Lc = U S V^T: S holds the
// Hankel singular values (square roots of the eigenvalues of P Q). The kept
// r states: x_r = S_r^-1/2 U_r^T Lo^T x, x ~ Lc V_r S_r^-1/2 x_r. The error
// is bounded: ||G - G_r||_inf <= 2 (s_{r+1} + ... + s_n).
//
// The check: sigma_max(G(j w)) of the full and the reduced system over a
// frequency grid (Jacobi SVD of each frequency response).
#pragma once

#include <vector>

#include "ambsynth/control/state_space.h"

namespace ambsynth {

enum class ModalRanking { kFrequency, kDominance };

struct ModalTruncationOptions {
  ModalRanking ranking = ModalRanking::kFrequency;
  bool match_dc = false;
};

struct ReducedModel {
  StateSpace system;
  /// Modal: the kept eigenvalues (a pair once, imag > 0); balanced: empty.
  std::vector<std::complex<double>> kept;
  /// Balanced: every Hankel singular value, descending; modal: empty.
  std::vector<double> hankel;
  /// Balanced: 2 sum of the removed Hankel singular values (the H-infinity
  /// error bound); modal: 0.
  double error_bound = 0.0;
};

/// Keeps `states` states (a complex pair counts 2 and is not split: a count
/// that would split one throws). Throws std::invalid_argument for states
/// outside [1, n] and std::runtime_error when the eigen-decomposition fails.
ReducedModel ModalTruncation(const StateSpace& g, int states,
                             const ModalTruncationOptions& options = {});

/// Balanced truncation to `states` states. Throws std::invalid_argument for
/// an unstable system (an eigenvalue with Re >= 0) or states outside [1, n].
ReducedModel BalancedTruncation(const StateSpace& g, int states);

/// G(j w) of a large dense system at many frequencies: A balanced (dgebal
/// scaling) and reduced once to Hessenberg form, A = S Q H Q^T S^-1, then
/// (j w - H) X = Q^T S^-1 B per frequency by elimination with adjacent-row
/// pivoting, O(n^2) per input instead of a fresh O(n^3) LU.
class FrequencyResponder {
 public:
  explicit FrequencyResponder(const StateSpace& g);
  Eigen::MatrixXcd operator()(double w) const;

 private:
  Eigen::MatrixXd H_, B_, C_, D_;
};

/// sigma_max(G(j w)) at each w (rad/s).
std::vector<double> MaxSingularValues(const StateSpace& g, const std::vector<double>& w);

}  // namespace ambsynth
