// Close calls decided on the full model: the roots of a reduced closed loop
// that lie within a thin damping cone of the stability boundary are refined
// to eigenvalues of the full sparse descriptor, and their sign is taken from
// the refined value only when its error bound cannot change it.
//
// Why. The pseudo-modal reduction (analysis/closed_loop_modal.h) moves a
// lightly damped closed-loop root by a little: on the flywheel a 1.22 kHz
// pair sits at Re = +0.42, +0.26 and -0.06 1/s with 107 modes, 133 modes and
// the full model (damping ratios -5.5e-5, -3.4e-5, +7.8e-6). Near the
// stability boundary this is enough to turn the verdict, and both reduced
// levels agree on the wrong side. A root farther from the axis than
// kCloseCallDamping (in damping ratio, 16x the largest reduction error
// measured on the flywheel) keeps its side; one inside is decided here.
//
// Method, per cluster of reduced roots (roots within 1 % of each other's
// magnitude, e.g. the x and y pair of an isotropic rotor at standstill): one
// sparse complex LU (UMFPACK) of sigma E - A at the cluster's centre sigma and
// one of its adjoint; subspace inverse iteration on k + 2 vectors (k the
// cluster's roots), 10 steps, for the right and the left invariant subspace;
// Rayleigh-Ritz on the pencil (A, E) in the right subspace. Each reduced root
// takes the nearest unused Ritz value; the shift moves to the cluster's Ritz
// values for up to 3 more rounds of 3 steps until their backward errors are
// at rounding level. The error of a refined root is estimated to first order
// from the residual R = A X - E X Theta of the Ritz values that coincide with
// it to 1e-6 (one, or a semisimple double root as a group) and their left
// Ritz vectors Y: the exact eigenvalues are those of
// Theta + (Y^H E X)^-1 Y^H R up to second order, so bound = 2 ||(Y^H E X)^-1
// Y^H R|| + 1e-13 |lambda|. (The normwise bound ||R|| / sigma_min(Y^H E X)
// is orders too loose on this badly scaled descriptor, whose stiffness rows
// are 1e9 times its kinematic ones; the left Ritz values are checked
// against it.) A refined root is decided when |Re lambda| exceeds ten times
// its bound; its backward error ||r|| / (|lambda| ||E||_1 + ||A||_1) must be
// below 1e-10 and the refined value within 5 % of the reduced one
// (otherwise the iteration found another root, and the refinement refuses).
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "ambsynth/system/closed_loop.h"

namespace ambsynth {

/// Roots with |damping ratio| <= this are close calls (decided on the full model).
inline constexpr double kCloseCallDamping = 1e-3;

struct RefinedRoot {
  std::complex<double> reduced;  ///< the reduced model's root (s-plane)
  std::complex<double> lambda;   ///< the full model's, when ok
  double backward_error = 0.0;
  double bound = 0.0;    ///< first-order error bound of lambda
  bool ok = false;       ///< refined: converged, near its start, bound finite
  bool decided = false;  ///< and |Re lambda| > 10 bound: its side is certain
  std::string message;   ///< why not, when !ok or !decided
};

/// The full descriptor's roots nearest the `reduced` ones (each with
/// Im >= 0, conjugates not repeated), in the same order.
std::vector<RefinedRoot> RefineOnFullModel(const Descriptor& full,
                                           const std::vector<std::complex<double>>& reduced);

/// A root's damping ratio -Re / |lambda| (0 at the origin).
inline double DampingRatioOf(std::complex<double> l) {
  const double a = std::abs(l);
  return a > 0 ? -l.real() / a : 0.0;
}

}  // namespace ambsynth
