// Certified count of the unstable closed-loop roots of a loop whose
// controllers change, by the argument principle on the return difference
// relative to a base design: no eigen-solve per design.
//
// The loop at one speed is a plant P (LoopPlant, analysis/closed_loop_modal.h:
// the analysed model split at the controllers) closed by one SISO controller
// K_j per axis, u = K e. For a base design K0 (closed loop A0, eigen-
// decomposed once) and a design K:
//
//   det(x I - A) / det(x I - A0) = [det(x I - Ak) / det(x I - Ak0)] f(x),
//   f(x) = det(I - T0(x) (K(x) - K0(x))),  T0 = (I - P K0)^-1 P,
//
// x = s (continuous) or z (sampled data); T0 is the base closed loop's
// transfer from a command added to u to e, in pole-residue form from its
// eigenvectors (checked against direct solves at sample points). Counting
// roots outside the stability region (Re s > 0, |z| > 1) on the boundary
// (s = j w, w: 0 -> inf; z = e^{j theta}, theta: 0 -> pi; by conjugate
// symmetry the other half is the mirror, and f -> 1 at s -> inf, z -> inf):
//
//   Z = Z0 + Zk - Zk0 - Delta / pi,   Delta = the phase change of f on the half,
//
// Z0 the base's unstable roots (its eigenvalues), Zk, Zk0 the controllers'
// unstable poles (their small eigenproblems).
//
// Evidence. Delta is summed over an adaptive partition of the contour: an
// interval [a, b] of the parameter is accepted when h max(|g(a)|, |g(b)|) <=
// max_step and log(f(b)/f(a)) agrees with the trapezoid h (g(a) + g(b)) / 2
// to `consistency`, g = d log f / dt = tr(M^-1 M') dx/dt, M = I - T0 (K - K0);
// otherwise it is halved. A root or pole of f near the contour is therefore
// resolved by the halving (its d log f / dt grows like 1 / distance), and one
// on it stops the halving. The count is certified when every interval is
// accepted, no interval is shorter than `resolution` times its distance from
// the contour's start (a root within ~1e-7 relative of the boundary is not
// counted either way), |f| stays above `min_abs` and Delta / pi is an integer
// to 0.05. Otherwise the count is not certified, with the reason, and the
// caller decides by eigenvalues (the verdict of ClosedLoopModalSolver).
//
// Conventions: the verdict's tolerance marks Re(lambda) <= tol |lambda| as
// stable (tol = 1e-9); the count's boundary is Re s = 0 with roots within the
// resolution refused, so a certified count equals the eigenvalue verdict.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/analysis/full_refine.h"
#include "ambsynth/control/state_space.h"

namespace ambsynth {

struct StabilityCountOptions {
  double unstable_tolerance = 1e-9;  ///< as ClosedLoopModalOptions (for Z0 and Zk)
  int initial_level = 5;             ///< 2^7 intervals to start with
  int memo_level = 14;        ///< base values kept at 2^14 + 1 points per boundary (8 MB at 4 axes)
  double max_step = 0.8;      ///< rad: h |d log f / dt| per interval
  double consistency = 0.05;  ///< |log(f_b / f_a) - trapezoid|
  double resolution = 1e-7;   ///< shortest interval relative to its parameter
  double min_abs = 1e-13;     ///< |f| below: a root on the contour
  int max_points = 40000;
  /// Continuous: the frequency (rad/s) at the middle of the parameter,
  /// w = w_ref tan(pi t / 2).
  double w_ref = 0.0;
  /// The counter also keeps the boundaries of damping ratio
  /// +-close_call_damping (Count's `damping`; each boundary's memo is built on
  /// its first count); <= 0: none.
  double close_call_damping = kCloseCallDamping;
};

struct StabilityCount {
  bool certified = false;
  int unstable = 0;      ///< roots outside the stability region (when certified)
  std::string reason;    ///< why it is not certified
  int points = 0;        ///< contour evaluations (base values reused included)
  int fresh_points = 0;  ///< of which the base loop's transfer was not kept (computed anew)
  double winding = 0.0;  ///< Delta / pi
  double min_abs = 0.0;  ///< min |f| on the contour
  double at_hz = 0.0;    ///< where the evidence failed (Hz), when not certified
};

/// One controller as its chain of SISO blocks in series (continuous or
/// discrete matrices, as the plant): the transfer is the product.
using ControllerBlocks = std::vector<StateSpace>;

/// One axis of a port-form plant (LoopPlant::ports): its controller chain and
/// its actuator (system/closed_loop.h ActuatorModel: inputs [u, r, r'],
/// output F, at most 16 states).
struct AxisDesign {
  ControllerBlocks controller;
  StateSpace actuator;
};

/// Geometry changes. A new actuator geometry (turns, gap, pole area, bias)
/// changes Ks, Ki, L, R, the back-EMF and the current loop inside the plant
/// the controllers close, so the plant of a design is no longer the base's.
/// The port form splits the loop at the actuators as well: the plant
/// (ClosedLoopModalSolver::PortPlant) is then the structure, sensors and
/// anti-alias filters alone, the same for every geometry and controller, and
/// axis j is closed by H_j = [A_u K_j, A_r, A_v] (its actuator's responses to
/// u, r, r', the first one through the controller), a 1 x 3 row:
///
///   det(x I - A) / det(x I - A0) = [det(x I - Ah) / det(x I - Ah0)] f(x),
///   f(x) = det(I - (H(x) - H0(x)) T0(x)),  T0 = (I - P H0)^-1 P,
///
/// T0 the base closed loop's transfer from a force added at the ports to
/// [e; r; r'] (3 na x na), Ah the controllers' and actuators' states: the
/// same count as above with Zk the unstable poles of the controllers and
/// actuators. The port plant's reduced basis is the base design's (the
/// pseudo-modal basis of the bearings' nominal stiffness at the base
/// geometry): another geometry is analysed in that basis, its close calls
/// refined on its own full model as before.
class StabilityCounter {
 public:
  /// `plant` and the base controllers (one chain per axis) at one speed.
  StabilityCounter(LoopPlant plant, std::vector<ControllerBlocks> base,
                   StabilityCountOptions options);
  /// A port-form plant (LoopPlant::ports) and the base design per axis.
  StabilityCounter(LoopPlant ports, std::vector<AxisDesign> base, StabilityCountOptions options);
  ~StabilityCounter();
  StabilityCounter(const StabilityCounter&) = delete;
  StabilityCounter& operator=(const StabilityCounter&) = delete;

  /// False when the base cannot serve (its eigenvectors do not reproduce T0,
  /// a base mode on the boundary): message() says why; Count then refuses.
  bool ok() const;
  const std::string& message() const;
  int base_unstable() const;  ///< Z0
  int base_states() const;
  const LoopPlant& plant() const;

  /// The count for controllers `k` (one chain per axis, the same plant):
  /// the roots outside the stability region (damping = 0), or, continuous
  /// loops only, the roots of damping ratio below `damping` =
  /// +-options.close_call_damping (the boundary is then the two rays
  /// s = w (-damping +- j sqrt(1 - damping^2)), w >= 0: the same count with
  /// Z0, Zk, Zk0 taken for that region). Thread-safe.
  StabilityCount Count(const std::vector<ControllerBlocks>& k, double damping = 0.0) const;
  /// The same for a port-form counter: a design per axis.
  StabilityCount Count(const std::vector<AxisDesign>& design, double damping = 0.0) const;
  bool ports() const;

 private:
  void Init(LoopPlant plant, std::vector<ControllerBlocks> base, std::vector<StateSpace> actuators);
  StabilityCount CountDesign(const std::vector<ControllerBlocks>& k,
                             const std::vector<StateSpace>* actuators, double damping) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A level's count of unstable roots with its close calls decided on the full
/// model (analysis/full_refine.h), continuous loops:
///  1. the count below damping +zc (zc = kCloseCallDamping): none, stable;
///  2. else the count below -zc: one or more, unstable (the reported number is
///     the count at the boundary, damping 0: roots in the cone are not refined,
///     the verdict does not depend on them);
///  3. else (every root of damping < zc is within the cone) or when a count is
///     not certified: the reduced loop's eigenvalues (dgeevx); with no root
///     below -zc its cone roots are refined on the full model (`full`), and
///     each refined root's side decides; a refinement that is not decided
///     hands the verdict to the dense eigenvalues of the full model.
/// `counter` may be null (a plant's first design: step 3 directly). Sampled
/// data (no full sparse model: the exact sampled-data loop of the full model
/// would need the matrix exponential of the full plant), or `full` empty: the
/// count at the boundary (else the reduced eigenvalues) decides, and with
/// `report_close_calls` a stable verdict reports in `close_calls` its roots
/// of damping ratio below zc, which the reduced model decided (the count
/// below zc first: the sweep asks it of the check level, which runs for
/// stable designs only, so that a stable design without close calls costs
/// one count there as before).
struct DecidedCount {
  int unstable = 0;
  int counts = 0, points = 0;  ///< contour counts made and their evaluations
  bool reduced_eigen = false;  ///< step 3 ran
  int refined = 0;             ///< cone roots decided on the full model (pairs once)
  bool full_eigen = false;     ///< the dense full model decided
  int close_calls = 0;  ///< no full model, stable: roots of damping < zc the reduced model decided
  std::string reason;   ///< why a step did not conclude (first one)
};
DecidedCount DecideCount(const StabilityCounter* counter, const LoopPlant& plant,
                         const std::vector<ControllerBlocks>& k,
                         const std::function<Descriptor()>& full, bool report_close_calls = true,
                         double tolerance = 1e-9);

/// The same for a port-form plant and counter (`counter` may be null).
DecidedCount DecideCount(const StabilityCounter* counter, const LoopPlant& ports,
                         const std::vector<AxisDesign>& design,
                         const std::function<Descriptor()>& full, bool report_close_calls = true,
                         double tolerance = 1e-9);

/// The reference: the unstable eigenvalues (Re lambda > tolerance |lambda|,
/// sampled data through log(z) / T) of `plant` closed by `k` (dgeevx).
int EigenvalueCount(const LoopPlant& plant, const std::vector<ControllerBlocks>& k,
                    double tolerance = 1e-9);
int EigenvalueCount(const LoopPlant& ports, const std::vector<AxisDesign>& design,
                    double tolerance = 1e-9);

/// A port-form plant closed by a design per axis (states [plant; per axis the
/// controller's then the actuator's]).
Eigen::MatrixXd CloseAtPorts(const LoopPlant& ports, const std::vector<AxisDesign>& design);

/// The controllers of `specs` at `omega` as the analysed model of `solver`
/// realises them, block by block (the delay-model chain, control/controller.h
/// ControllerChain of DelayModelController, or the Tustin chain,
/// control/digital.h DiscreteChain).
std::vector<ControllerBlocks> AnalysedControllerBlocks(const ClosedLoopModalSolver& solver,
                                                       const std::vector<ControllerSpec>& specs,
                                                       double omega);

/// The design of every axis of `bearings` (axis j: bearing j / 2) for a
/// port-form plant of `solver` (continuous): AnalysedControllerBlocks and
/// ActuatorModel.
std::vector<AxisDesign> AnalysedAxisDesigns(const ClosedLoopModalSolver& solver,
                                            const std::vector<BearingSpec>& bearings,
                                            const std::vector<ControllerSpec>& specs, double omega);
/// The same from chains already realised (AnalysedControllerBlocks), one per
/// axis of `bearings`.
std::vector<AxisDesign> AxisDesigns(const std::vector<ControllerBlocks>& k,
                                    const std::vector<BearingSpec>& bearings);

}  // namespace ambsynth
