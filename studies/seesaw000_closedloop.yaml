# seesaw000_closedloop: the `000` see-saw beam on its two differential actuators, closed by a PID
#   whose gains come from pole placement, and the closed loop reduced to 10 states with the
#   singular-value check of the thesis's sec. 5.1.
# Model: configs/rotors/seesaw000_damped.yaml (seesaw000.yaml with damping; 81 nodes, 161 free DOF: y and pitch per node, pinned at the
#   centre) with an actuator at each end (nodes 1 and 81), the thesis's (configs/bearings/
#   seed000_actuator.yaml: N = 350, 2 mm, 1 cm^2, 1.1 ohm; at the 0.65 A bias Ki = 2.50 N/A,
#   Ks = 813 N/m, not the thesis's quoted 11.77 N/A and 18,000 N/m: see that file).
# Assumptions (not in the thesis): a current amplifier of 1 A/V and 1 kHz bandwidth, a sensor of
#   1000 V/m and 10 kHz, structural damping of 0.5 % at 100 Hz (stiffness-proportional; without any,
#   the collocated loop's phase lag destabilises the undamped bending modes above 500 Hz).
# Controller: per actuator a PID by characteristic-polynomial matching (control/pole_placement.h,
#   the `003` seed's method) for the rigid pitch mode: the mass an end actuator carries is
#   J / (2 r^2) = (0.462 kg x 0.5^2 / 12) / (2 x 0.25^2) = 0.077 kg; requested poles: a pair at
#   15 Hz with damping 0.6 and a real pole at -2 pi 15 Hz (alpha 1), the fourth (current loop) at
#   -(2 pi 1 kHz - 2 pi 15 Hz x 2.2). The thesis's controller is a self-tuning pole placement on an
#   identified ARMAX model: the identification runs here (below), the self-tuning loop in the time
#   simulation does not yet.
# Reduction (analyses.model_reduction): the closed loop's compliance at the actuators (forces at
#   nodes 1 and 81 to the displacements there), 350 states (the thesis: 324, its beam without the
#   coils, sensors and controller) reduced to 10 (the thesis: 10) by modal truncation (the lowest
#   modes) and by balanced truncation (Hankel singular values), checked by the largest singular
#   value of the full and reduced frequency responses over 1 Hz - 2 kHz (the thesis's check).
# Identification (analyses.identification, the thesis's sec. 4 method: RLS of an ARMAX model): the
#   loop from the left controller's injection to its input, reduced to 4 states and sampled at
#   2 kHz, driven by white noise for 4000 samples (2 s), fitted by recursive least squares with
#   ARX orders 4/4 (the plant's own, so its exact coefficients are known). The thesis identified
#   its beam from measured data with noise; here the data are simulated and noise-free, so the
#   estimate converges to the plant: the relative parameter error falls from 1 to 1.7e-5 (the
#   prior P0 = 1e10 I sets that floor; with output noise the floor is statistical instead).
# Not built yet (issue 17): the self-tuning pole-placement loop in the time simulation.
# Run:    ambsynth run studies/seesaw000_closedloop.yaml --out /tmp/seesaw_cl
# Expect: the closed loop stable at rest (least damped: the 725 Hz bending mode at 4.5 %); the pitch
#   pair at 15.28 Hz natural frequency, damping 0.603 (requested 15 Hz, 0.6: the beam's flexibility,
#   the back-EMF and the roll-off move it by 1.9 %); model_reduction.csv and report.html "Model
#   reduction": the 10-state models follow the full response's peaks; largest error relative to
#   the full response's peak: modal truncation 4.6 %, balanced truncation 1.6 % (within its bound
#   2 sum of the removed Hankel singular values, 4.3 times the error); reduced_modal.json and
#   reduced_balanced.json hold the reduced models (A, B, C, D); identification.csv: the parameter
#   error per sample down to 1.7e-5 at the last, identification_parameters.csv the coefficients.
# Checked by tests/analyses/model_reduction_test.cc.
study:
  name: seesaw000_closedloop
  description: >-
    Seed 000 see-saw beam on its two actuators, PID by pole placement, closed loop reduced to 10
    states with the singular-value check (thesis sec. 5.1)
model:
  include: ../configs/rotors/seesaw000_damped.yaml
  bearings:
    - name: left
      rotor_node: 1
      actuator: {include: ../configs/bearings/seed000_actuator.yaml}
      amplifier: {gain: 1 A/V, bandwidth: 1 kHz, max_voltage: 24 V}
      sensor: {gain: 1000 V/m, bandwidth: 10 kHz}
    - name: right
      rotor_node: 81
      actuator: {include: ../configs/bearings/seed000_actuator.yaml}
      amplifier: {gain: 1 A/V, bandwidth: 1 kHz, max_voltage: 24 V}
      sensor: {gain: 1000 V/m, bandwidth: 10 kHz}
controllers:
  - pole_placement: {mass: 0.077 kg, natural_frequency: 15 Hz, damping: 0.6, alpha: 1}
    cutoff: 3 kHz
analyses:
  closed_loop: {speeds: [0 rpm]}
  model_reduction:
    states: 10
    inputs: [force.n1.y, force.n81.y]
    outputs: [disp.left.y, disp.right.y]
    frequencies: {from: 1 Hz, to: 2 kHz, points: 200, scale: log}
  identification:
    input: inject.left.y
    output: ctrl_in.left.y
    states: 4
    sample_rate: 2 kHz
    samples: 4000
    p0: 1e10
