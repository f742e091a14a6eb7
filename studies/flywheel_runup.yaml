# A run-up of the flagship design (studies/flywheel_baseline.yaml: the same
# machine, bearings and controller) under its imbalance, from 100 to 20,000
# rpm at 1000 rpm/s: through the low peaks of its imbalance response (the
# housing on its mounts, about 230 and 355 rpm), across the four switches of
# its notch schedule (6X-13X on at 6000 rpm, 8X at 8000, 15X and 20X at 9000,
# the 7500 rad/s notch at 16,000 rpm), through the right bearing's 9992 and
# 10,103 rpm peaks, to the operating speed; beside the steady-state imbalance
# response every 50 rpm.
#
# Run (from the repository root):
#   ambsynth run studies/flywheel_runup.yaml --out /tmp/flywheel_runup
# Cost: about 18 minutes of one core (measured 17.6 min wall on a 2-core
# machine running a second job; 2.96 million BDF2 steps, 300 MB), nearly all
# of it the time simulation: at rtol 1e-6 BDF2 takes about 450 steps per
# revolution, so the cost grows with the speed (the last 2 s, 18,000-20,000
# rpm, take a quarter of it). BDF orders up to 5 saved 20 % on a 1 s piece at
# 19,000-20,000 rpm (CVODE's stability-limit detection holds the order down
# on this model's lightly damped high modes). A nightly job, not an
# interactive one; tests/analyses/flywheel_runup_test.cc runs two pieces of
# it (100-5800 rpm, and 4500-7500 rpm across the first switch).
#
# What to expect (the run of 2026-12-22, on a 100 rpm steady-state grid):
#  - the orbit radius at both bearings (rotor minus stator; the machine is
#    isotropic, so the imbalance orbit is a forward circle whose radius is the
#    response amplitude) follows the steady-state response to 0.6-0.8 % from
#    1500 to 5800 rpm, and within 1.4-4.4 % above (the run-up at 1000 rpm/s
#    lags the steady state where the response grows with the speed: at 20,000
#    rpm 3.201 um at the left bearing against the steady 3.195 um, 1.210
#    against 1.225 um at the right); the right bearing's response dips to
#    0.03 um near 14,000 rpm (its antiresonance), where the relative
#    difference is large and the absolute one 0.01 um;
#  - at each notch switch the steady-state response steps (the right
#    bearing's 1X response from 0.267 to 0.285 um across 6000 rpm: the
#    notches change the loop) and the orbit follows the new steady state
#    within about 10 rpm (10 ms), without a transient of its own: the notches
#    switched on start at their equilibrium (summary.json notch_switches: 408
#    states below 6000 rpm, 472 above 16,000 rpm);
#  - through the low peaks the bearings' relative motion is of nanometres
#    (the housing moves with the rotor there); the run-up's amplitude differs
#    from the steady state's by up to 20 %, as a passage through a sharp
#    resonance does. This study's 50 rpm grid under-resolves those peaks for
#    API 617 (warnings say so; the flagship's refined grid resolves them).
study:
  name: flywheel_runup
  description: >-
    The flagship design run up from 100 to 20,000 rpm at 1000 rpm/s under its imbalance,
    across its notch schedule: the orbit at both bearings against the steady-state
    imbalance response.
model: {include: ../configs/rotors/flywheel137.yaml}
numerics:
  modes: 160  # the flagship's
controllers:
  - include: ../configs/controllers/flywheel_flagship.yaml
disturbances:
  # The flagship's imbalance (seed L614-616).
  imbalance:
    - {node: 81, mass: 4.435 kg, eccentricity: 0.635 um, phase: 0 deg}
    - {node: 113, mass: 4.435 kg, eccentricity: 0.635 um, phase: 90 deg}
analyses:
  harmonic_response: {speeds: {from: 100 rpm, to: 20000 rpm, points: 399}}
  time_simulation:
    speed: {from: 100 rpm, to: 20000 rpm, rate: 1000 rpm/s}
    duration: 19.9 s
    output_step: 0.5 ms
    integrator: {max_order: 2}
    imbalance: true
    outputs: [disp.brg_left.x, disp.brg_left.y, disp.brg_right.x, disp.brg_right.y]
