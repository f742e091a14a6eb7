// Open-loop modal analysis of the structure at a spin speed.
//
// Problem: (lambda^2 M + lambda (C + Omega G) + K + Omega Kc) v = 0 on the
// free DOFs, Kc the circulatory stiffness of internal damping of spinning
// bodies (rotor/rotor_model.h RotorModel::Kc; skew-symmetric).
//
// Numerics (see README "Numerics"): the assembled first-order matrix of a
// fine FE mesh has a norm of order omega_max^2 (1e18 with lumped masses and
// short elements), and dense dgeev on it gives absolute eigenvalue errors of
// eps * ||A||, enough to invent unstable low modes. ambsynth therefore
//  1. computes a real, speed-independent modal basis once per structure
//     (M-orthonormal eigenvectors of K) from the *inverse* symmetric pencil
//     M phi = mu (K + sigma M) phi, mu = 1/(omega^2 + sigma), whose low modes
//     are the largest mu and are computed to relative accuracy even when M
//     has tiny (lumped rotary) entries;
//  2. projects M, K, C, G and Kc onto the first n modes (so gyroscopic,
//     damping and circulatory coupling between retained modes is kept at
//     every speed; the basis is that of the symmetric part of K alone) and
//     solves the 2n first-order problem in the scaled state
//     [S y, y'] with S = diag(omega_k), whose norm is omega_max, not
//     omega_max^2, with LAPACK dgeevx (balanced);
//  3. checks convergence in n by solving again with fewer modes and reports
//     the largest relative change of the in-band eigenvalues;
//  4. refines every reported eigenpair on the full sparse quadratic problem
//     by nonlinear inverse iteration (complex sparse LU, UMFPACK), so the
//     reported backward error
//        ||Q(lambda) v|| / ((|lambda|^2 ||M|| + |lambda| ||C + Omega G||
//                            + ||K + Omega Kc||) ||v||)
//     (1-norms) is that of the full model, near machine precision.
//
// Refine or refuse. A reduced eigenvalue is only an estimate: with heavily
// damped bearings (damping ratios of 0.5 and more) a mode's |lambda| can lie
// far above its damped frequency, beyond the basis retained for the band, and
// the estimate is then off by tens of per cent, or is a spurious eigenvalue
// of the reduced model that the full model does not have. So the candidates
// are the reduced eigenvalues up to 1.5 times the band, each is refined, and
// the band is applied to the refined eigenvalue: damped frequency up to
// max_frequency and |lambda| up to 10 times it (an overdamped mode that decays
// within a tenth of a band period is not a mode of the band: e.g. internal
// damping of high FE modes gives eigenvalues at the spin frequency with decay
// rates of 1e7 1/s and more). When a candidate does not
// refine (inverse iteration does not converge, or converges to another mode:
// MAC below 0.8 or a jump beyond 5 % of |lambda|), the solve is repeated with
// twice the retained modes, up to max(4 n, n + 24) (at most 400 and the
// number of DOFs); a candidate that still does not refine is refused, not
// reported as a mode (ModalResult::refused), and the run warns. Every mode
// of `modes` is therefore refined (backward error near machine precision),
// unless refinement is switched off (numerics.refine: false).
//
// Eigenvalues lambda = sigma + j omega are reported with omega >= 0:
// f = omega / 2 pi, damping ratio zeta = -sigma / |lambda|, log dec =
// -2 pi sigma / omega. Whirl is forward when every node with a visible orbit
// turns x -> y (with the spin), backward when every such node turns the other
// way, mixed otherwise (also for planar orbits and real eigenvalues).
// Rigid-body modes (basis omega^2 below 1e-6 of the shift, i.e. below
// 0.01 Hz by default; zero eigenvalues, Jordan blocks of the first-order form)
// are reported once per independent shape with lambda = 0 exactly; rounding
// would otherwise show them as pairs +-delta with damping ratios of +-1.
// At Omega = 0 an isotropic rotor has double eigenvalues; each such pair is
// rotated within its eigenspace into its forward and backward members, so
// Campbell tracking starts from circular shapes.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ambsynth/rotor/rotor_model.h"

namespace ambsynth {

/// Models with more free DOFs than this compute their basis by sparse
/// shift-invert Lanczos (Spectra) instead of a dense dsygvd of the whole
/// pencil: only the lowest modes, up to kSparseModes of them (the retention
/// rule keeps at most 400 and its finer levels at most about 500).
inline constexpr long kSparseModalDofs = 3000;
inline constexpr long kSparseModes = 520;

enum class Whirl { kForward, kBackward, kMixed };
std::string ToString(Whirl w);

struct ModalOptions {
  /// Upper end of the band of reported modes (Hz); <= 0: all modes of the basis.
  double max_frequency_hz = 0.0;
  /// Retained structural modes; 0: all basis modes up to 5x the band (at least
  /// 4 beyond the band when they lie below 30x the band; at most 400).
  int modes = 0;
  /// Modes of the coarser level of the convergence check; 0: about 2/3 of `modes`.
  int check_modes = 0;
  /// Shift of the inverse pencil (rad/s)^2; <= 0: (2 pi 10 Hz)^2.
  double shift = 0.0;
  /// Refine reported eigenpairs on the full model.
  bool refine = true;
  int max_refine_iterations = 8;
};

struct Mode {
  std::complex<double> lambda;  ///< 1/s
  double freq_hz = 0.0;
  double damping_ratio = 0.0;
  double logdec = 0.0;
  Whirl whirl = Whirl::kMixed;
  Eigen::VectorXcd shape;  ///< full DOF vector, max translation = 1 (real)
  double backward_error = 0.0;
  bool refined = false;
  /// |lambda(n modes) - lambda(check modes)| / |lambda|; NaN if not matched.
  double convergence_change = 0.0;
  /// "structure" for structural modes; for closed-loop modes dominated by
  /// non-structural states, the block that participates most (e.g.
  /// "brg_left.x.controller", "brg_left.x.current", "brg_left.x.sensor").
  std::string label = "structure";
  /// Share of the structural states in the mode (participation factors, 0-1).
  double structure_participation = 1.0;
  // Closed-loop modes only (analysis/closed_loop_modal.h); NaN / -1 otherwise.
  /// Largest |L_j(j w)| over the bearing axes j on the refined grid around the
  /// mode, where (Hz) and on which axis (2 bearing + axis).
  double loop_gain_peak = std::numeric_limits<double>::quiet_NaN();
  double loop_gain_peak_hz = std::numeric_limits<double>::quiet_NaN();
  int loop_gain_axis = -1;
  /// Index of the study's exclusion the mode matches (-1: none), and whether
  /// it is out of the verdict (matched and gain-stabilised).
  int exclusion = -1;
  bool excluded = false;
  /// Re(lambda) > tolerance |lambda| (set by the closed-loop solver).
  bool unstable = false;
};

struct ModalResult {
  double speed = 0.0;       ///< rad/s
  std::vector<Mode> modes;  ///< ascending frequency; every one refined (unless refine is off)
  /// Eigenvalues of the reduced model in the band that did not refine to an
  /// eigenpair of the full model even with the largest basis (header
  /// "Refine or refuse"): not modes of the model, not in `modes`, reported
  /// so that the run can warn (their backward error says how far off they are).
  std::vector<Mode> refused;
  /// Largest relative change of a mode's reduced eigenvalue between the
  /// check level and the retained level, over all modes and over the modes
  /// not refined: only the latter says anything about the reported numbers
  /// (a refined eigenpair is exact to its backward error whatever the basis).
  double max_convergence_change = 0.0;
  double max_unrefined_convergence_change = 0.0;
  double max_backward_error = 0.0;
  int unrefined = 0;       ///< modes reported unrefined (refinement off)
  int retained_modes = 0;  ///< of the level the modes come from
  int check_modes = 0;
  bool ok = true;
  std::string message;
};

/// Fills freq, damping ratio and log dec from lambda.
void FillModalQuantities(Mode* mode);

/// Whirl of a full-DOF shape.
Whirl ClassifyWhirl(const Eigen::VectorXcd& shape, int nodes);

/// Modal assurance criterion |a^H b|^2 / (|a|^2 |b|^2) on all DOFs, with the
/// rotations (rad) multiplied by `rotation_length` (m) so that they weigh like
/// translations; translations alone cannot tell modes apart when few nodes
/// are free to translate.
double Mac(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b, double rotation_length);

/// Speed-independent modal basis and projected matrices of a structure; then
/// Solve(Omega) per speed. Immutable after construction: Solve is const and
/// may run on several threads.
/// The 1-norm (largest column sum of |a_ij|) of a sparse matrix: the scale of
/// the backward errors here and in analysis/full_refine.h.
double OneNorm(const SparseMatrixD& a);

class ModalSolver {
 public:
  /// Builds the basis for the model's K (or for `K_full`, full size, when
  /// given: the UCS map swaps bearing stiffnesses), with the model's C (or
  /// `C_full`) and the model's circulatory stiffness Kc() (or `Kc_full`, full
  /// size, or empty (0x0) to leave it out): Solve(Omega) uses K + Omega Kc.
  ModalSolver(const RotorModel& model, const ModalOptions& options);
  ModalSolver(const RotorModel& model, const ModalOptions& options, const SparseMatrixD& K_full,
              const SparseMatrixD& C_full);
  ModalSolver(const RotorModel& model, const ModalOptions& options, const SparseMatrixD& K_full,
              const SparseMatrixD& C_full, const SparseMatrixD& Kc_full);
  ~ModalSolver();

  ModalResult Solve(double omega) const;

  const RotorModel& model() const { return model_; }
  const ModalOptions& options() const { return options_; }
  int retained_modes() const { return n_; }
  int check_modes() const { return n_check_; }
  /// Basis natural frequencies squared (rad/s)^2, ascending (all computed).
  const Eigen::VectorXd& basis_omega2() const { return omega2_; }
  const Eigen::MatrixXd& basis() const { return phi_; }
  /// Projected gyroscopic matrix (n x n).
  const Eigen::MatrixXd& reduced_G() const { return Gr_; }
  /// Mean element length (m), the rotation weight of Mac().
  double mac_length() const { return mac_length_; }
  bool ok() const { return ok_; }
  const std::string& message() const { return message_; }

  /// Eigenvalues of the reduced first-order problem with the first m modes
  /// (all of them, both signs of omega).
  Eigen::VectorXcd ReducedEigenvalues(double omega, int m) const;

 private:
  bool SparseLowestModes(const SparseMatrixD& Ksym, long* computed, double band_top);
  void Build(const SparseMatrixD& K_full, const SparseMatrixD& C_full,
             const SparseMatrixD& Kc_full);
  /// The reduced first-order matrix with the first m basis modes (and S).
  Eigen::MatrixXd ReducedMatrix(double omega, int m, Eigen::VectorXd* S) const;
  struct Refiner;

  const RotorModel& model_;
  ModalOptions options_;
  SparseMatrixD Mf_, Kf_, Cf_, Gf_, Kcf_;  // free-DOF matrices (Kcf_ empty: no Kc)
  double norm_M_ = 0, norm_K_ = 0, norm_C_ = 0, norm_G_ = 0;
  Eigen::MatrixXd phi_;           // free x all basis modes
  Eigen::VectorXd omega2_;        // all basis modes
  Eigen::MatrixXd Kr_, Cr_, Gr_;  // n x n (Kr = Lambda + projected skew part of K)
  Eigen::MatrixXd Kcr_;           // n x n projected Kc (empty: no Kc)
  double shift_ = 0.0;
  double mac_length_ = 1.0;
  int n_ = 0, n_check_ = 0, n_max_ = 0;
  bool ok_ = true;
  std::string message_;
};

}  // namespace ambsynth
