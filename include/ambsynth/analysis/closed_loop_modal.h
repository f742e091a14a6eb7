// Closed-loop eigen-analysis and stability of structure + AMBs + controllers.
//
// Numerics (README "Numerics"; never dense dgeev on the assembled first-order
// matrix): the structure is reduced once per model in a real modal basis Phi
// of the pencil (K + K_nom, M), K_nom the bearings' nominal stiffness (their
// equivalent PD stiffness when given, else Ks, so the basis sees supported
// bearing nodes) — the pseudo-modal method. At each speed the closed loop
// (system/closed_loop.h) is projected, q = Phi eta, with the coil, sensor and
// controller states kept in physical form, and the reduced first-order
// matrix in the scaled state [S eta, eta', w], S = diag(omega_k), goes to
// dgeevx (balanced) with left and right eigenvectors. Convergence: the same
// with the first `check_modes` basis vectors; each in-band eigenvalue is
// matched to the nearest one of the coarser level and the largest relative
// change is reported. Backward errors are those of the reduced matrix the
// verdict is taken from: ||A_r v - lambda v|| / (||A_r||_1 ||v||).
//
// Labels: participation factors p_i = |l_i r_i| / sum |l r| (invariant to the
// scaling of states); a mode whose structural states hold at least half is
// "structure", otherwise it is named after the block with the largest share
// ("<bearing>.<axis>.controller" — notch and filter poles —, ".current",
// ".sensor"). Controller modes are reported but labelled, not mixed with
// structural ones.
//
// Stability at a speed, over the modes with damped frequency up to the band
// (default: twice the highest P/D roll-off or low-pass corner of the
// controllers): spectral abscissa max Re(lambda), minimum damping ratio and
// log dec, the highest stable modal frequency (the largest frequency of a
// stable mode below the lowest-frequency unstable mode, over all retained
// modes: the seed's Table 1), and the verdict: stable when no mode in the band
// has Re(lambda) > 1e-9 |lambda| (undamped structural modes, e.g. of a
// housing with no damping, are marginal, not unstable: rounding gives their
// real parts either sign at ~1e-13 |lambda|). Unstable retained modes above
// the band are counted and reported separately (unstable_above_band): they do
// not enter the verdict, as in the seed's "maximum stable modal frequency",
// but a harmonic response near them is not a steady state.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "ambsynth/analysis/modal.h"
#include "ambsynth/system/closed_loop.h"

namespace ambsynth {

struct ClosedLoopModalOptions {
  double band_hz = 0.0;  ///< stability band; <= 0: default (see header)
  int modes = 0;         ///< retained structural modes; 0: ModalSolver's rule for 5x the band
  int check_modes = 0;   ///< coarser level; 0: about 2/3
  double shift = 0.0;    ///< basis pencil shift, as ModalOptions
  double unstable_tolerance = 1e-9;
};

struct StabilityMetrics {
  double spectral_abscissa = 0.0;  ///< 1/s, max Re over in-band modes
  double min_damping_ratio = 0.0;
  double min_logdec = 0.0;
  double max_stable_freq_hz = 0.0;
  bool stable = true;
  /// Retained modes above the band that are unstable (not part of the verdict,
  /// reported so that an engineer sees them), and the lowest such frequency.
  int unstable_above_band = 0;
  double lowest_unstable_above_band_hz = 0.0;
};

struct ClosedLoopModalResult {
  ModalResult modal;  ///< in-band modes (imag >= 0), labelled, with structural shapes
  StabilityMetrics stability;
  int states = 0;          ///< closed-loop states of the full model
  int reduced_states = 0;  ///< states of the analysed reduced model
};

/// The modal basis of the pseudo-modal method (see header): the first `n`
/// real modes of (K + K_nom, M) up to the band, and the state scaling. It
/// depends on the structure, the basis stiffness, the modal options and the
/// band only, so candidates of a sweep that change nothing of these share one
/// (study/runner.h AnalysisCache).
struct ClosedLoopBasis {
  Eigen::MatrixXd phi;    ///< free-DOF basis vectors, n columns
  Eigen::VectorXd scale;  ///< S_k = sqrt(max(omega_k^2, floor))
  int n = 0, n_check = 0;
  double band_hz = 0.0;
  double mac_length = 1.0;
  bool ok = true;
  std::string message;
};

/// Computes the basis for a band (options.band_hz ignored; pass the solver's).
ClosedLoopBasis ComputeClosedLoopBasis(const RotorModel& model, const SparseMatrixD& basis_K,
                                       const ClosedLoopModalOptions& options, double band_hz);

class ClosedLoopModalSolver {
 public:
  /// `basis_K` is the full-size stiffness for the basis (K + K_nom); `def` the
  /// loop definition (its M, K, C, G are the structure without bearing springs).
  ClosedLoopModalSolver(const RotorModel& model, ClosedLoopDefinition def,
                        const SparseMatrixD& basis_K, const ClosedLoopModalOptions& options);
  /// With a basis computed before (ComputeClosedLoopBasis for this model and
  /// band); the solver keeps a reference to it.
  ClosedLoopModalSolver(const RotorModel& model, ClosedLoopDefinition def,
                        std::shared_ptr<const ClosedLoopBasis> basis,
                        const ClosedLoopModalOptions& options);
  ~ClosedLoopModalSolver();

  ClosedLoopModalResult Solve(double omega) const;

  /// The reduced first-order model analysed at `omega` with `m` modes (m <= 0:
  /// the retained count): states [S eta; eta'; w]. Also returns the map
  /// x_full ~= T x_reduced in `T` when asked (full = [q; q'; w]).
  Eigen::MatrixXd ReducedMatrix(double omega, int m, Eigen::MatrixXd* B = nullptr,
                                Eigen::MatrixXd* C = nullptr, Eigen::MatrixXd* D = nullptr,
                                Eigen::MatrixXd* T = nullptr) const;

  const ClosedLoopDefinition& definition() const { return def_; }
  int retained_modes() const { return n_; }
  int check_modes() const { return n_check_; }
  double band_hz() const { return band_hz_; }
  bool ok() const { return ok_; }
  const std::string& message() const { return message_; }
  double mac_length() const { return mac_length_; }

 private:
  struct Eig;
  Eig SolveLevel(const ClosedLoopBlocks& blocks, int m, bool vectors) const;
  Eigen::MatrixXd Reduce(const ClosedLoopBlocks& blocks, int m, Eigen::MatrixXd* B = nullptr,
                         Eigen::MatrixXd* C = nullptr, Eigen::MatrixXd* D = nullptr,
                         Eigen::MatrixXd* T = nullptr) const;

  void Adopt(std::shared_ptr<const ClosedLoopBasis> basis);

  const RotorModel& model_;
  ClosedLoopDefinition def_;
  ClosedLoopModalOptions options_;
  std::shared_ptr<const ClosedLoopBasis> basis_;
  const Eigen::MatrixXd* phi_ = nullptr;
  const Eigen::VectorXd* scale_ = nullptr;  // S_k
  int n_ = 0, n_check_ = 0;
  double band_hz_ = 0.0;
  double mac_length_ = 1.0;
  bool ok_ = true;
  std::string message_;
};

/// Default band (Hz): twice the highest roll-off / low-pass corner of the
/// controllers (P and D time constants, low-pass), else twice the highest
/// lead pole or notch centre, else 1000 Hz.
double DefaultStabilityBandHz(const std::vector<ControllerSpec>& controllers);

}  // namespace ambsynth
