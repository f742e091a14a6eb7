// The closed loop of structure, magnetic bearings and controllers at a spin
// speed, as one linear system with named states, inputs and outputs.
//
// Structure (free DOFs q, the rotor model without the bearings' equivalent
// springs):  M q'' + (C + Omega G) q' + K' q = sum_j t_j Ki_j ic_j + B_f f
// with K' = K - sum_j Ks_j t_j t_j^T: the actuator force F_j = Ki ic_j + Ks r_j
// along the bearing axis j pulls the rotor further off centre (Ks > 0), i.e. a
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
//  - controller chain (control/controller.h) realised at Omega (tracking
//    notches, schedule): input y_j + inject_j, output u_j.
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

/// Assembles the loop at spin speed `omega` (rad/s). Throws std::invalid_argument
/// on inconsistent definitions.
ClosedLoopBlocks AssembleClosedLoop(const ClosedLoopDefinition& def, double omega);

/// First-order descriptor form E x' = A x + B u, y = C x + D u with
/// x = [q; q'; w] and E = blkdiag(I, M, I) (sparse).
struct Descriptor {
  SparseMatrixD E, A, B, C, D;
  std::vector<SignalInfo> states, inputs, outputs;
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

/// The input and output signals of the loop of `def` (names as above, in matrix
/// order); they depend only on the bearings and the force/output nodes.
std::vector<SignalInfo> ClosedLoopInputs(const std::vector<BearingSpec>& bearings,
                                         const std::vector<int>& force_nodes);
std::vector<SignalInfo> ClosedLoopOutputs(const std::vector<BearingSpec>& bearings,
                                          const std::vector<int>& output_nodes);

/// The default signal nodes of a study: a force input at each bearing's rotor
/// node, displacement outputs at each bearing's rotor and stator nodes (in
/// bearing order, without repeats); `extra_*` are appended.
void DefaultSignalNodes(const std::vector<BearingSpec>& bearings, std::vector<int>* force_nodes,
                        std::vector<int>* output_nodes);

/// Index of a named input/output; -1 if absent.
int FindSignal(const std::vector<SignalInfo>& list, const std::string& name);

}  // namespace ambsynth

namespace ambsynth {

/// Steady-state harmonic responses of the loop of one speed at frequencies w,
/// on the second-order form (no first-order linearisation of the structure):
///   [ K' - w^2 M + j w D        -Fw      ] [q]   [Fu]
///   [ -(Awq + j w Awv)      j w I - Aw   ] [w] = [Bw] u
///   y = (Cq + j w Cv) q + Cw w + Du u,
/// by sparse complex LU (UMFPACK) whose symbolic analysis is done once and
/// reused for every frequency of this speed.
class HarmonicSolver {
 public:
  explicit HarmonicSolver(const ClosedLoopBlocks& blocks);
  ~HarmonicSolver();
  /// Outputs (ny x k) for k complex input phasor vectors (nu x k) at w (rad/s).
  Eigen::MatrixXcd Solve(double w, const Eigen::MatrixXcd& inputs);
  const ClosedLoopBlocks& blocks() const { return b_; }

 private:
  struct Impl;
  const ClosedLoopBlocks& b_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ambsynth
