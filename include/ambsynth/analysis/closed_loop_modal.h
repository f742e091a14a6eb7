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
// dgeevx (balanced) with right eigenvectors.
//
// The retained modes are the first `modes` basis vectors (default: every
// basis mode up to 5x the band, see ModalOptions). The band (default
// DefaultStabilityBandHz) contains every controller pole and zero.
//
// Verdict. A loop is stable at a speed when every eigenvalue of the analysed
// (reduced) model has Re(lambda) <= tol |lambda| (tol = 1e-9: undamped modes
// are marginal, rounding gives their real parts either sign at ~1e-13
// |lambda|), except modes left out by an explicit exclusion that is justified
// (below). Real eigenvalues count (damping ratio -1 for a positive one: the
// rigid-body instability of an unsupported rotor). Every mode's frequency,
// damping, label and loop gain are reported; the worst one (lowest damping
// ratio) is named.
//
// Close calls. On continuous loops a mode in the verdict within
// kCloseCallDamping (1e-3) of the boundary in damping ratio is refined on the
// full sparse model (analysis/full_refine.h) and its side (and reported
// eigenvalue, `refined`) taken from there: the reduction can move such a
// root across the axis. The finer level leaves its roots in that cone to the
// same refined modes. The exact sampled-data loop has no sparse full model:
// its close calls stay with the reduced model and a stable verdict reports
// how many (StabilityMetrics::close_calls).
//
// Exclusions. A study may leave modes out of the verdict only by a
// ModeExclusion (frequency range and/or label, with a reason). A matching
// mode is excluded only when it is gain-stabilised: the open-loop gain of
// every bearing axis (other loops closed), |L_j(j w)| = |1 / S_j - 1|, stays
// below `max_loop_gain` (default 0.5, -6 dB) on a refined grid around the
// mode (w_k (1 + delta t), t in [-1, 1], delta = clamp(10 |zeta_k|, 2 %, 20 %),
// 41 points, the largest refined by a finer local grid). Otherwise the
// exclusion is refused and the mode stays in the verdict. Both are reported.
//
// Loop gain per mode. S_j comes from the modal expansion of the analysed
// model, S_j(s) = D_jj + sum_k (C R)_jk (R^-1 B)_kj / (s - lambda_k) (R the
// right eigenvectors), so the refined grids cost nothing next to the eigen-
// solve; its agreement with the full sparse model is tested. A structural
// mode whose |L| peak stays below 1 is gain-stabilised, else phase-
// stabilised (if stable).
//
// Convergence. The same loop is solved again with a finer level of
// `check_modes` > `modes` basis vectors (eigenvalues only); every retained
// eigenvalue is matched to the nearest eigenvalue of the finer level and the
// largest relative change over the whole retained spectrum is reported. The
// finer level's verdict (its eigenvalues not matched to an excluded mode)
// must agree: `verdict_converged`; a loop whose verdict changes with the
// number of modes is not stable.
//
// Backward errors are those of the reduced matrix the verdict is taken from:
// ||A_r v - lambda v|| / (||A_r||_1 ||v||).
//
// Labels: participation factors p_i = |(R^-1)_ki R_ik| (invariant to the
// scaling of states); a mode whose structural states hold at least half is
// "structure", otherwise it is named after the block with the largest share
// ("<bearing>.<axis>.controller" — notch and filter poles —, ".current",
// ".sensor").
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "ambsynth/analysis/modal.h"
#include "ambsynth/system/closed_loop.h"

namespace ambsynth {

/// Leaves matching modes out of the verdict when they are gain-stabilised.
struct ModeExclusion {
  double above_hz = 0.0;  ///< the mode's damped frequency >= above_hz
  double below_hz = 0.0;  ///< and < below_hz (<= 0: no upper limit)
  /// And the mode's label is this one or starts with "<label>." (empty: any),
  /// e.g. "structure", "brg_left.x.controller" or "brg_left".
  std::string label;
  std::string reason;          ///< why (required by the config loader)
  double max_loop_gain = 0.5;  ///< |L| bound of gain stabilisation (absolute; 0.5 = -6 dB)
  bool Matches(const Mode& m) const;
};

struct ClosedLoopModalOptions {
  double band_hz = 0.0;  ///< band of the basis; <= 0: DefaultStabilityBandHz
  int modes = 0;         ///< retained structural modes; 0: ModalSolver's rule for 5x the band
  int check_modes = 0;   ///< finer level (> modes); 0: modes + max(8, modes / 4)
  double shift = 0.0;    ///< basis pencil shift, as ModalOptions
  double unstable_tolerance = 1e-9;
  std::vector<ModeExclusion> exclusions;
  /// Digital controllers: analyse the continuous delay model (system/closed_loop.h
  /// kStates) instead of the exact sampled-data loop.
  bool delay_model = false;
};

/// The model a verdict is taken from at one speed (and what `export` writes):
/// continuous, x' = A x + B u, y = C x + D u, or sampled data (T > 0),
/// x[k+1] = A x[k] + B u[k]. Inputs are the inject signals and outputs the
/// ctrl_in signals of every bearing axis (the loop gains come from them).
struct AnalysedLoop {
  Eigen::MatrixXd A, B, C, D;
  double T = 0.0;  ///< sample period (s); 0: continuous
  /// Sampled data: the continuous plant (structure, coils, sensors, anti-alias)
  /// on the first rows/columns of the state, for the branch of each mode.
  Eigen::MatrixXd Ap;
  std::vector<SignalInfo> states, inputs, outputs;
  int structural_modes = 0;  ///< states 0..2m-1 are [S eta; eta']
  int full_states = 0;       ///< states of the assembled full model
};

/// The loop split at the controllers: the plant they close, x' = A x + B u
/// (sampled data, T > 0: x[k+1] = A x[k] + B u[k]), e = C x, with u_j the
/// output and e_j the input (without injection) of axis j's controller. The
/// analysed loop is this plant closed by the controllers (CloseAtControllers).
///
/// The port form (ClosedLoopModalSolver::PortPlant, continuous loops): the
/// loop split at the actuators as well, `ports` true, u_j the force F_j
/// along axis j and e the stacked [ctrl_in; r; r'] (3 rows per axis, in
/// groups: C has 3 na rows), closed per axis by its controller and its
/// actuator (system/closed_loop.h AssemblePortPlant, ActuatorModel).
struct LoopPlant {
  Eigen::MatrixXd A, B, C;
  double T = 0.0;
  int structural_modes = 0;
  bool ports = false;
  std::vector<SignalInfo> states;
};

/// Closes `plant` with one SISO controller per axis (continuous or discrete
/// matrices alike): xc_j' = Ac xc_j + Bc (e_j + inject_j),
/// u_j = Cc xc_j + Dc (e_j + inject_j). States [plant; controllers in axis
/// order]; `B_inject` the inject inputs (the controller input is C x + inject).
void CloseAtControllers(const LoopPlant& plant, const std::vector<StateSpace>& controllers,
                        Eigen::MatrixXd* A, Eigen::MatrixXd* B_inject);

struct StabilityMetrics {
  double spectral_abscissa = 0.0;  ///< 1/s, max Re over the modes in the verdict
  double min_damping_ratio = 0.0;
  double min_logdec = 0.0;
  double max_stable_freq_hz = 0.0;  ///< below the lowest unstable mode (seed 002 Table 1)
  bool stable = true;
  int modes = 0;           ///< retained modes (imag >= 0)
  int unstable_modes = 0;  ///< unstable modes in the verdict
  /// The mode of lowest damping ratio in the verdict: frequency, real part, damping, label.
  double worst_freq_hz = 0.0, worst_real = 0.0, worst_damping_ratio = 0.0;
  std::string worst_label;
  double lowest_unstable_hz = 0.0;  ///< lowest unstable mode in the verdict (0: none)
  int excluded = 0;                 ///< modes out of the verdict by a justified exclusion
  int excluded_unstable = 0;        ///< of which unstable (an instability the loop cannot touch)
  int refused = 0;                  ///< matched an exclusion but not gain-stabilised: kept in
  std::vector<double> excluded_hz, refused_hz;  ///< their frequencies (Hz), ascending
  int check_unstable_modes = 0;  ///< unstable modes of the finer level (not matched to excluded)
  bool verdict_converged = true;
  /// Modes in the verdict whose eigenvalue moves by at least its distance to
  /// the imaginary axis between the two levels (|d lambda| >= |Re lambda|):
  /// the sign of their real part is not settled by the check.
  int undecided = 0;
  double max_convergence_change = 0.0;  ///< over every retained mode
  /// A stable verdict's roots within kCloseCallDamping (analysis/full_refine.h)
  /// of the boundary that the reduced model decided because there is no full
  /// model to refine them on (the exact sampled-data loop); continuous loops
  /// refine theirs on the full model (0 here). Roots: a complex pair counts 2.
  int close_calls = 0;
};

class ModalLoopGain;

/// The verdict over a range of speeds: stable when stable at every speed.
/// The worst mode is the one of lowest damping ratio over all speeds.
struct StabilityOverSpeed {
  bool stable = true;
  int speeds = 0, unstable_speeds = 0, unconverged_speeds = 0;
  double first_unstable_speed = 0.0, last_unstable_speed = 0.0;  ///< rad/s
  double worst_speed = 0.0;                                      ///< rad/s
  double worst_freq_hz = 0.0, worst_damping_ratio = 0.0, worst_real = 0.0;
  std::string worst_label;
  double lowest_unstable_hz = 0.0;     ///< over the speeds (0: none)
  double spectral_abscissa_max = 0.0;  ///< 1/s
  double min_damping_ratio = 0.0;
  double max_stable_freq_hz = 0.0;  ///< lowest over the speeds
  int unstable_modes_max = 0, excluded_max = 0, refused_max = 0, excluded_unstable_max = 0;
  int undecided_max = 0;
};
StabilityOverSpeed SummariseStability(const std::vector<double>& speeds,
                                      const std::vector<StabilityMetrics>& per_speed);

struct ClosedLoopModalResult {
  /// Every retained mode (imag >= 0), labelled, with structural shapes, loop
  /// gains and exclusion flags (Mode's closed-loop fields).
  ModalResult modal;
  StabilityMetrics stability;
  int states = 0;          ///< closed-loop states of the full model
  int reduced_states = 0;  ///< states of the analysed reduced model
  int check_states = 0;    ///< states of the finer level
  /// The analysed model's modal expansion of S per axis (cheap evaluations).
  std::shared_ptr<const ModalLoopGain> expansion;
};

/// The modal basis of the pseudo-modal method (see header): the first
/// `n_check` (>= n) real modes of (K + K_nom, M), and the state scaling. It
/// depends on the structure, the basis stiffness, the modal options and the
/// band only, so candidates of a sweep that change nothing of these share one
/// (study/runner.h AnalysisCache).
struct ClosedLoopBasis {
  Eigen::MatrixXd phi;    ///< free-DOF basis vectors, n_check columns
  Eigen::VectorXd scale;  ///< S_k = sqrt(max(omega_k^2, floor)), n_check entries
  int n = 0, n_check = 0;
  double band_hz = 0.0;
  double mac_length = 1.0;
  bool ok = true;
  std::string message;
};

/// Computes the basis for a band (options.band_hz ignored; pass the solver's).
ClosedLoopBasis ComputeClosedLoopBasis(const RotorModel& model, const SparseMatrixD& basis_K,
                                       const ClosedLoopModalOptions& options, double band_hz);

bool IsSampledData(const std::vector<ControllerSpec>& controllers);

class ClosedLoopModalSolver {
 public:
  /// `basis_K` is the full-size stiffness for the basis (K + K_nom); `def` the
  /// loop definition (its M, K, C, G are the structure without bearing springs).
  /// `max_speed` (rad/s) is the top of the speed range (tracking notches enter
  /// the default band there).
  ClosedLoopModalSolver(const RotorModel& model, ClosedLoopDefinition def,
                        const SparseMatrixD& basis_K, const ClosedLoopModalOptions& options,
                        double max_speed = 0.0);
  /// With a basis computed before (ComputeClosedLoopBasis for this model and
  /// band); the solver keeps a reference to it.
  ClosedLoopModalSolver(const RotorModel& model, ClosedLoopDefinition def,
                        std::shared_ptr<const ClosedLoopBasis> basis,
                        const ClosedLoopModalOptions& options);
  ~ClosedLoopModalSolver();

  ClosedLoopModalResult Solve(double omega) const;

  /// Whether the loop is stable at `omega`, cheaply: the eigenvalues of the
  /// retained level only; when one is unstable and the options have
  /// exclusions, the full Solve decides. For the validity of steady-state
  /// results at speeds outside the closed-loop analysis (harmonic response,
  /// sensitivity); the verdict of the closed-loop analysis is Solve's.
  bool StableAt(double omega) const;

  /// The model the verdict is taken from at `omega` with `m` modes (m <= 0: the
  /// retained count): the reduced continuous loop, or for digital controllers
  /// the sampled-data loop (the reduced kOpen plant discretised exactly with
  /// its zero-order hold and delays, linalg/sampled.h, and the Tustin
  /// controllers, control/digital.h). Throws std::invalid_argument when the
  /// digital axes do not share one sample rate.
  AnalysedLoop Analysed(double omega, int m = 0) const;

  /// The reduced first-order model of the kStates loop at `omega` with `m`
  /// modes (m <= 0: the retained count): states [S eta; eta'; w]. Also returns
  /// the map x_full ~= T x_reduced in `T` when asked (full = [q; q'; w]).
  Eigen::MatrixXd ReducedMatrix(double omega, int m, Eigen::MatrixXd* B = nullptr,
                                Eigen::MatrixXd* C = nullptr, Eigen::MatrixXd* D = nullptr,
                                Eigen::MatrixXd* T = nullptr) const;
  /// The same reduction of the kOpen plant (no controller states and no
  /// amplifier delay; inputs command_in.<axis>): the plant a sampled
  /// controller drives through its hold (the time simulation's sampled mode).
  Eigen::MatrixXd ReducedOpenMatrix(double omega, int m, Eigen::MatrixXd* B = nullptr,
                                    Eigen::MatrixXd* C = nullptr, Eigen::MatrixXd* D = nullptr,
                                    Eigen::MatrixXd* T = nullptr) const;

  /// The analysed loop at `omega` with `m` modes split at the controllers: the
  /// plant (the reduced kPlant loop, or for digital controllers the sampled
  /// kOpen plant with its delay lines, as Analysed) and, for any controllers of
  /// this loop, their realisation in the analysed model (Controllers: the
  /// delay-model chain, or the Tustin chain). CloseAtControllers(Plant(w, m),
  /// Controllers(def.controllers, w)) is Analysed(w, m) up to the state order
  /// of the continuous form.
  LoopPlant Plant(double omega, int m = 0) const;
  std::vector<StateSpace> Controllers(const std::vector<ControllerSpec>& controllers,
                                      double omega) const;
  /// The reduced port form of the loop at `omega` with `m` modes (LoopPlant):
  /// it does not depend on the actuators, the amplifiers or the controllers.
  /// Continuous loops only (analog controllers or the delay model); throws
  /// std::invalid_argument for the exact sampled-data loop.
  LoopPlant PortPlant(double omega, int m = 0) const;
  bool sampled() const { return IsSampledData(def_.controllers) && !options_.delay_model; }
  const ClosedLoopModalOptions& options() const { return options_; }

  const ClosedLoopDefinition& definition() const { return def_; }
  int retained_modes() const { return n_; }
  int check_modes() const { return n_check_; }
  double band_hz() const { return band_hz_; }
  bool ok() const { return ok_; }
  const std::string& message() const { return message_; }
  double mac_length() const { return mac_length_; }

 private:
  AnalysedLoop Build(const ClosedLoopBlocks& loop, int m) const;
  LoopPlant SampledPlant(const ClosedLoopBlocks& loop, const Eigen::MatrixXd& Ap,
                         const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                         const Eigen::MatrixXd& D, int m) const;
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

/// Default band (Hz): the highest pole or zero frequency of the controllers —
/// P and D roll-off corners, integrator corner, every lead zero and pole, fixed
/// notch centres, tracking notch centres at `max_speed` (rad/s), low-pass
/// corner, Pade delay poles (~ order / delay) — else 1000 Hz.
double DefaultStabilityBandHz(const std::vector<ControllerSpec>& controllers,
                              double max_speed = 0.0);

/// Per-axis |L_j(j w)| = |1 / S_j(j w) - 1| of a solved analysed model (used
/// by the solver and tested against the full model): `values` and right
/// eigenvectors R of its A, B and C restricted to the inject inputs and
/// ctrl_in outputs (one column / row per axis, in axis order), D their
/// feedthrough. Continuous (T = 0): S(j w) = D + C R (j w - Lambda)^-1 R^-1 B;
/// sampled data: the same at z = e^{j w T}, the loop seen at the sampler.
class ModalLoopGain {
 public:
  ModalLoopGain(const Eigen::VectorXcd& values, const Eigen::MatrixXcd& vectors,
                const Eigen::MatrixXd& B_inject, const Eigen::MatrixXd& C_ctrl,
                const Eigen::MatrixXd& D, const Eigen::MatrixXcd* vectors_inverse = nullptr,
                double T = 0.0);
  /// S_jj(j w) for every axis.
  Eigen::VectorXcd Sensitivity(double w) const;
  /// max over axes of |1 / S_j - 1| and the axis.
  double MaxLoopGain(double w, int* axis = nullptr) const;

 private:
  Eigen::VectorXcd values_;
  Eigen::MatrixXcd RC_;  ///< residues of S_jj per eigenvalue (k, j)
  Eigen::VectorXd D_;
  double T_ = 0.0;
};

/// Whether any controller is digital (the verdict then comes from the
/// sampled-data loop unless ClosedLoopModalOptions::delay_model).
bool IsSampledData(const std::vector<ControllerSpec>& controllers);

}  // namespace ambsynth
