// The analytic rigid-mass AMB rig of the closed-loop tests: a 5 kg mass on
// one magnetic bearing (two identical axes, x and y), coil current loop with
// back-EMF, a first-order sensor and a P + D chain with different roll-offs
// (tests/system/closed_loop_test.cc writes its characteristic polynomial).
// RigModel() is the same mass as a RotorModel (one imported node, x and y
// free) for the closed-loop modal solver.
#pragma once

#include "ambsynth/magnetics/actuator.h"
#include "ambsynth/magnetics/bearing.h"
#include "ambsynth/rotor/rotor_model.h"
#include "ambsynth/system/closed_loop.h"

namespace ambsynth::testing {

struct Rig {
  double m = 5.0;  // kg
  BearingSpec brg;
  ControllerSpec ctrl;
  ClosedLoopDefinition def;
  // Derived.
  double Ki, Ks, L, R, Kpa, ga, Kb, Gs, ws;
};

inline Rig MakeRig() {
  Rig r;
  BearingSpec& b = r.brg;
  b.name = "brg";
  b.rotor_node = 0;
  b.stator_node = -1;
  b.actuator.turns = 120;
  b.actuator.gap = 0.5e-3;
  b.actuator.pole_area = 3e-4;
  b.actuator.pole_angle = 22.5 * 3.14159265358979323846 / 180;
  b.actuator.bias_current = 2.0;
  b.actuator.winding.resistance = 0.8;
  b.amplifier.gain = 0.6;
  b.amplifier.bandwidth_hz = 1500.0;
  b.sensor_x.gain = 8000.0;
  b.sensor_x.bandwidth_hz = 5000.0;
  b.sensor_y = b.sensor_x;
  b.sensor_y.angle = 0.5 * 3.14159265358979323846;
  ControllerSpec& c = r.ctrl;
  c.kp = 3.0;
  c.tau_p = 1.0 / (2 * 3.14159265358979323846 * 1000.0);
  c.kd = 0.004;
  c.tau_d = 1.0 / (2 * 3.14159265358979323846 * 1500.0);
  ClosedLoopDefinition& d = r.def;
  // One node; rotations fixed, so the free DOFs are x, y.
  d.M = SparseMatrixD(2, 2);
  d.M.insert(0, 0) = r.m;
  d.M.insert(1, 1) = r.m;
  d.K = SparseMatrixD(2, 2);
  d.C = SparseMatrixD(2, 2);
  d.G = SparseMatrixD(2, 2);
  d.free_index = {0, 1, -1, -1};
  d.bearings = {b};
  d.controllers = {c, c};
  d.force_nodes = {0};
  d.output_nodes = {0};
  d.nodes = 1;
  const Actuator act(b.actuator);
  const Amplifier amp(b.amplifier, act.Resistance(), act.Inductance());
  r.Ki = act.Ki();
  r.Ks = act.Ks();
  r.L = act.Inductance();
  r.R = act.Resistance();
  r.Kpa = amp.LoopGain();
  r.ga = b.amplifier.gain;
  r.Kb = act.BackEmfCoefficient();
  r.Gs = b.sensor_x.gain;
  r.ws = 2 * 3.14159265358979323846 * b.sensor_x.bandwidth_hz;
  return r;
}

/// The rig's mass as a model: one node whose x and y are free (an imported body).
inline RotorModelSpec RigModel(const Rig& r) {
  RotorModelSpec spec;
  spec.name = "rig";
  BodySpec body;
  body.name = "mass";
  ImportedMatrices im;
  im.M = SparseMatrixD(2, 2);
  im.M.insert(0, 0) = r.m;
  im.M.insert(1, 1) = r.m;
  im.K = SparseMatrixD(2, 2);
  im.dof_map = {{0, 0}, {0, 1}};
  im.nodes = 1;
  body.imported = im;
  spec.bodies.push_back(body);
  return spec;
}

}  // namespace ambsynth::testing
