// The closed loop of structure, magnetic bearings and controllers at a spin
// speed, as one linear system with named states, inputs and outputs.
//
// Structure (free DOFs q, the rotor model without the bearings' equivalent
// springs):  M q'' + (C + Omega G) q' + K' q = sum_j t_j Ki_j ic_j + B_f f
// with K' = K + Omega Kc - sum_j Ks_j t_j t_j^T: Kc is the circulatory
// stiffness of internal damping of spinning bodies (rotor/rotor_model.h); the
// actuator force F_j = Ki ic_j + Ks r_j along the bearing axis j pulls the
// rotor further off centre (Ks > 0), i.e. a
// negative stiffness. r_j = t_j^T q is the rotor-minus-stator displacement
// along the axis; t_j has +d at the rotor node and -d at the stator node
// (reaction), d the axis direction (bearing frame_angle).
//
// Per bearing axis j (states named "<bearing>.<axis>.<block>..."):
//  - current loop (amplifier with a PI loop whose zero is on the coil pole,
//    magnetics/bearing.h), states ic (A) and z (A s):
//      L ic' = Kpa (ga u - ic) + Kia z - R ic - Kb r',  z' = ga u - ic,
//      Kia = Kpa R / L, Kb = Ki / 2 (back-EMF), ga the transconductance;
//    the control-coil voltage is the amplifier output v = Kpa (ga u - ic) + Kia z
//    (= R ic + L ic' + Kb r');
//  - sensor (gain Gs, first-order bandwidth ws; ideal when 0): the measured
//    node minus its reference along the sensor direction s_j, plus runout:
//      ys' = ws (Gs (s_j^T q + runout_j) - ys);
//  - optional eddy-current lag of the force (actuator eddy_current_corner
//    we): ie' = we (ic - ie), force Ki ie instead of Ki ic;
//  - optional anti-alias filter of a digital controller (analog, part of the
//    sensor path): the controller input is its output plus inject_j;
//  - controller chain (control/controller.h) realised at Omega (tracking
//    notches, schedule): input y_j + inject_j, output u_j;
//  - optional amplifier delay (PWM, current sensing; magnetics/bearing.h)
//    between u_j and the current loop.
//
// Two forms (ControllerForm):
//  - kStates: the controllers' states are in the loop, for the continuous
//    eigen-analysis. An analog chain as it is; a digital chain by its delay
//    model (DelayModelController: the analog prototype followed by a Pade
//    approximant of the sample-and-hold and computation delay T/2 + tau_c),
//    and the amplifier delay by a Pade approximant. The delay model neglects
//    Tustin's frequency warping (a block prewarped at w_b responds at w as the
//    analog one at c_b tan(w T / 2) = w (1 + ((w T)^2 - (w_b T)^2) / 12 + ...):
//    a relative frequency error up to (w_b T)^2 / 12 well below w_b), the
//    hold's sinc magnitude (1 - (w T)^2 / 24) and aliasing; its Pade phase
//    error is below 1e-8 rad for w (T/2 + tau_c) < 0.3. Measured on the rig of
//    tests/analysis/sampled_data_test.cc (T = 0.1 ms, corners at 6250 and 9090
//    rad/s): its rigid-body poles 2 % from the exact sampled-data ones.
//  - kOpen: no controller states and no amplifier delay; inputs
//    "command_in.<b>.<axis>" (V) drive the amplifiers and "ctrl_in.<b>.<axis>"
//    is the controller's input. Frequency responses close every axis
//    algebraically at each frequency with AxisControllerResponse (exact for
//    analog chains and for the fundamental of sampled-data ones, delays
//    exact); the sampled-data eigen-analysis discretises this plant.
//
// Inputs (in this order): "runout.<b>.<axis>" (m) per sensor, "inject.<b>.<axis>"
// (V, added at the controller input: for sensitivity and loop gain), then
// "force.n<N>.x" / "force.n<N>.y" (N) at each requested force node.
// Outputs: "disp.<b>.<axis>" (m, rotor minus stator along the axis),
// "ctrl_in.<b>.<axis>" (V, controller input y + inject), "sensor.<b>.<axis>"
// (V), "current.<b>.<axis>" (A), "voltage.<b>.<axis>" (V, control-coil
// voltage), "command.<b>.<axis>" (V), then "node<N>.x" / "node<N>.y" (m) at
// each requested output node.
//
// ISO 14839-3 sensitivity of axis j with the other loops closed is
// S_j = ctrl_in_j / inject_j; the open-loop gain is L_j = 1 / S_j - 1.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "ambsynth/control/controller.h"
#include "ambsynth/magnetics/bearing.h"

namespace ambsynth {

using SparseMatrixD = Eigen::SparseMatrix<double>;

struct SignalInfo {
  std::string name;
  std::string unit;
  std::string
      block;  ///< "structure", "<bearing>.<axis>.current", "... .sensor", "... .controller.<part>"
};

/// Everything the closed loop is built from, in free-DOF coordinates.
struct ClosedLoopDefinition {
  SparseMatrixD M, K, C, G;     ///< free-DOF structure without bearing springs
  SparseMatrixD Kc;             ///< circulatory stiffness per unit speed (free DOFs), may be empty
  std::vector<int> free_index;  ///< full DOF -> free index or -1 (fixed)
  std::vector<BearingSpec> bearings;
  std::vector<ControllerSpec> controllers;  ///< per bearing axis: [2 b + 0] x, [2 b + 1] y
  std::vector<int> force_nodes;             ///< 0-based nodes with force inputs
  std::vector<int> output_nodes;            ///< 0-based nodes with displacement outputs
  int nodes = 0;
};

/// The loop at one speed in block form:
///   M q'' + D q' + K' q = Fw w + Fu u
///   w' = Aw w + Awq q + Awv q' + Bw u
///   y  = Cq q + Cv q' + Cw w + Du u
struct ClosedLoopBlocks {
  double omega = 0.0;
  SparseMatrixD M, D, Kp;  ///< D = C + Omega G, Kp = K'
  SparseMatrixD Fw, Fu;
  Eigen::MatrixXd Aw, Awq, Awv, Bw;  ///< dense: nw rows (Awq/Awv sparse in practice, small nw)
  Eigen::MatrixXd Cq, Cv, Cw, Du;
  std::vector<SignalInfo> w_states, inputs, outputs;
  int nq() const { return static_cast<int>(M.rows()); }
  int nw() const { return static_cast<int>(Aw.rows()); }
  int states() const { return 2 * nq() + nw(); }
};

/// kPlant: as kOpen (command inputs, no controller states) but with the
/// amplifier delay's Pade approximant of kStates: the plant the controller
/// chains of the continuous analysis close (analysis/stability_count.h).
enum class ControllerForm { kStates, kOpen, kPlant };

/// The loop split at the actuators, for designs that change the actuator
/// geometry (analysis/stability_count.h): the structure without the bearings'
/// negative stiffness (K + Omega Kc), the sensors and anti-alias filters, no
/// current loops; inputs "port.<b>.<axis>" (N, a force F_j along t_j: on the
/// rotor node, its reaction on the stator node), outputs per group of axes
/// ctrl_in (e_j, V), disp (r_j = t_j^T q, m), "disp_rate.<b>.<axis>" (r_j',
/// m/s). Closing axis j with ActuatorModel(bearing) driven by its controller
/// (u_j = K_j e_j) gives the kStates loop (continuous controllers and delay
/// models) with the same eigenvalues.
ClosedLoopBlocks AssemblePortPlant(const ClosedLoopDefinition& def, double omega);

/// A bearing axis's actuator as AssembleClosedLoop models it: the amplifier
/// delay (Pade, kPlant/kStates), the current loop, the eddy-current lag and the
/// force, inputs [u (controller output, V), r_j (m), r_j' (m/s)], output
/// F_j = Ki ic (or ie) + Ks r_j (N). States [delay; ic; z; ie].
StateSpace ActuatorModel(const BearingSpec& bearing);

/// The kStates loop at `omega` between named inputs and outputs as one dense
/// state-space model (every state; E^-1 applied): for analyses of the whole
/// loop that are dense anyway (model reduction, identification). An unknown
/// signal name is a std::logic_error (SignalIndex; names are checked at load).
StateSpace ClosedLoopStateSpace(const ClosedLoopDefinition& def, double omega,
                                const std::vector<std::string>& inputs,
                                const std::vector<std::string>& outputs);

/// Pade order of the delay model of a digital controller (kStates).
inline constexpr int kDelayModelPadeOrder = 4;

/// Assembles the loop at spin speed `omega` (rad/s) in `form` (see header).
/// Throws std::invalid_argument on inconsistent definitions.
ClosedLoopBlocks AssembleClosedLoop(const ClosedLoopDefinition& def, double omega,
                                    ControllerForm form = ControllerForm::kStates);

/// The continuous delay model of a chain: itself when analog; for a digital
/// chain its analog prototype with a Pade delay of T/2 + computation delay.
ControllerSpec DelayModelController(const ControllerSpec& spec);

/// What the kOpen plant's axis sees at w (rad/s), command_in = K(j w) ctrl_in:
/// the analog chain ControllerTf(j w), or the digital one
/// DiscreteControllerTf(e^{j w T}) SampledDataFactor(w) (control/digital.h),
/// times the amplifier delay e^{-j w delay}.
std::complex<double> AxisControllerResponse(const ControllerSpec& spec,
                                            const AmplifierSpec& amplifier, double omega, double w);
/// The same at several frequencies (a digital chain built once).
std::vector<std::complex<double>> AxisControllerResponses(const ControllerSpec& spec,
                                                          const AmplifierSpec& amplifier,
                                                          double omega,
                                                          const std::vector<double>& w);

/// First-order descriptor form E x' = A x + B u, y = C x + D u with
/// x = [q; q'; w] and E = blkdiag(I, M, I) (sparse).
struct Descriptor {
  SparseMatrixD E, A, B, C, D;
  std::vector<SignalInfo> states, inputs, outputs;
  /// Structural displacement states (states 0..nq-1; their velocities are
  /// nq..2nq-1, the coil, sensor and controller states follow).
  int nq = 0;
};
Descriptor ToDescriptor(const ClosedLoopBlocks& blocks);

/// Standard state space x' = A x + B u of the descriptor (E^-1 by a sparse LU
/// of M; dense where M^-1 K is dense).
struct SparseStateSpace {
  SparseMatrixD A, B, C, D;
};
SparseStateSpace ToStateSpace(const Descriptor& d);

/// Frequency responses H(j w) = C (j w E - A)^-1 B + D of the full model for the
/// given input and output indices, by sparse complex LU (UMFPACK) per frequency.
/// Result: [frequency][output][input].
std::vector<Eigen::MatrixXcd> FrequencyResponse(const Descriptor& d, const std::vector<double>& w,
                                                const std::vector<int>& inputs,
                                                const std::vector<int>& outputs);

/// Closed-loop frequency responses of the full model at spin speed `omega`:
/// the kOpen plant by sparse complex LU per frequency, every axis closed
/// algebraically with AxisControllerResponse:
///   u = (I - K P_eu)^-1 K P_ed d,   z = P_zd d + P_zu u.
/// `inputs` and `outputs` index the kStates signal lists (ClosedLoopInputs /
/// ClosedLoopOutputs). Result: [frequency][output][input].
std::vector<Eigen::MatrixXcd> ClosedLoopFrequencyResponse(const ClosedLoopDefinition& def,
                                                          double omega,
                                                          const std::vector<double>& w,
                                                          const std::vector<int>& inputs,
                                                          const std::vector<int>& outputs);

/// The same at one frequency at a time (the plant assembled once, the sparse
/// symbolic analysis reused): for searches such as peak refinement.
class ClosedLoopFrequencyEvaluator {
 public:
  ClosedLoopFrequencyEvaluator(const ClosedLoopDefinition& def, double omega,
                               std::vector<int> inputs, std::vector<int> outputs);
  ~ClosedLoopFrequencyEvaluator();
  /// [output][input] at w (rad/s).
  Eigen::MatrixXcd Evaluate(double w);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The input and output signals of the loop of `def` (names as above, in matrix
/// order); they depend only on the bearings and the force/output nodes.
std::vector<SignalInfo> ClosedLoopInputs(const std::vector<BearingSpec>& bearings,
                                         const std::vector<int>& force_nodes,
                                         ControllerForm form = ControllerForm::kStates);
std::vector<SignalInfo> ClosedLoopOutputs(const std::vector<BearingSpec>& bearings,
                                          const std::vector<int>& output_nodes);

/// The default signal nodes of a study: a force input at each bearing's rotor
/// node, displacement outputs at each bearing's rotor and stator nodes (in
/// bearing order, without repeats); `extra_*` are appended.
void DefaultSignalNodes(const std::vector<BearingSpec>& bearings, std::vector<int>* force_nodes,
                        std::vector<int>* output_nodes);

/// Index of a named input/output; -1 if absent.
int FindSignal(const std::vector<SignalInfo>& list, const std::string& name);

/// The closed loop's signal names, built here only: ClosedLoopInputs,
/// ClosedLoopOutputs and the assembly name the signals with these, and every
/// analysis looks its signals up by them (once, then uses the index). `axis`
/// is 0 for x, 1 for y; `node` is 0-based (the names are 1-based).
namespace signal_name {
/// "<bearing>.<x|y>": the prefix of a bearing axis's signals and blocks.
std::string Axis(const std::string& bearing, int axis);
std::string Runout(const std::string& bearing, int axis);     ///< sensor runout input (m)
std::string Inject(const std::string& bearing, int axis);     ///< controller injection (V)
std::string Force(int node, int axis);                        ///< "force.n<N>.<x|y>" (N)
std::string CommandIn(const std::string& bearing, int axis);  ///< open controller input (V)
std::string Disp(const std::string& bearing, int axis);       ///< rotor minus stator (m)
std::string CtrlIn(const std::string& bearing, int axis);     ///< controller input (V)
std::string Sensor(const std::string& bearing, int axis);     ///< sensor output (V)
std::string Current(const std::string& bearing, int axis);    ///< coil current (A)
std::string Voltage(const std::string& bearing, int axis);    ///< coil voltage (V)
std::string Command(const std::string& bearing, int axis);    ///< controller output (V)
std::string Node(int node, int axis);                         ///< "node<N>.<x|y>" (m)
}  // namespace signal_name

/// The index of a signal that must exist (std::logic_error naming it otherwise).
int SignalIndex(const std::vector<SignalInfo>& list, const std::string& name);

/// The node (0-based) a signal name "<prefix><N>.x|y" names ("force.n", "node"),
/// with 1 <= N <= `nodes`; -1 when it is not of that form.
int SignalNode(const std::string& name, const std::string& prefix, int nodes);

}  // namespace ambsynth

namespace ambsynth {

/// Steady-state harmonic responses of the loop of one speed at frequencies w,
/// on the second-order form of the kOpen plant (no first-order linearisation
/// of the structure):
///   [ K' - w^2 M + j w D        -Fw      ] [q]   [Fu]
///   [ -(Awq + j w Awv)      j w I - Aw   ] [w] = [Bw] [d; command_in]
///   y = (Cq + j w Cv) q + Cw w + Du [d; command_in],
/// by sparse complex LU (UMFPACK) whose symbolic analysis is done once and
/// reused for every frequency of this speed; the controllers are closed per
/// frequency as in ClosedLoopFrequencyResponse. `blocks` must be the kOpen
/// assembly of `def` at its speed; inputs and outputs of Solve are those of
/// the kStates loop (the disturbance inputs, without command_in).
class HarmonicSolver {
 public:
  HarmonicSolver(const ClosedLoopDefinition& def, const ClosedLoopBlocks& blocks);
  ~HarmonicSolver();
  /// Outputs (ny x k) for k complex input phasor vectors (nu x k) at w (rad/s).
  Eigen::MatrixXcd Solve(double w, const Eigen::MatrixXcd& inputs);
  const ClosedLoopBlocks& blocks() const { return b_; }

 private:
  struct Impl;
  const ClosedLoopDefinition& def_;
  const ClosedLoopBlocks& b_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ambsynth
