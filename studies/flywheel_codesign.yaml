# Co-design of the flywheel's magnetic bearings and controller (issue 6; the
# `002` seed's "automated, computer search" of sec. 4.2, done as a constrained
# optimisation over actuator geometry and controller together).
#
# Why a co-design: the seed's controller on this representative bearing
# (studies/flywheel_baseline.yaml) is stable in the 2200 Hz band but needs a
# worst-case coil voltage of 5647 V (101 speeds; 150 V supply), and 18-22
# retained modes above the band are unstable: its three leads, read as
# unit-DC-gain leads, have a high-frequency gain of 18 x 4 x 6 = 432, which
# turns the sensor runout (Table 2: 23 harmonics up to 7.7 kHz at 20,000 rpm)
# into coil voltage. The structure of the controller below was chosen by hand
# before the search (scans with --set on the baseline, recorded here):
#   - one lead instead of three, centred low (2500 rad/s, gain 6: 73 V, stable
#     in band; without any lead the rigid-body modes near 150-240 Hz are
#     unstable, damping ratio down to -17 %; leads centred at 1000-1500 rad/s
#     raise the sensitivity peak to 4.6-10);
#   - no 1X notch: on from 16,000 rpm it makes its own pole unstable near
#     260-320 Hz with the low lead; the imbalance response it would remove
#     stays at 7 % of the catcher clearance without it;
#   - the seed's 6X/11X/12X/13X tracking notches, on from 6000 rpm (the
#     baseline turns them on at 4000 rpm; there 6X-13X = 400-870 Hz sits in the
#     loop's crossover and the sensitivity peaks at 3.9 for the start design
#     and at 4.5 for the first optimum, which constrained |S| at 20,000 rpm
#     only; from 6000 rpm the start design stays below 2.7 at every speed),
#     and fixed notches at 7500 (on from 16,000 rpm) and 10,500 rad/s.
# The search then sets the numbers.
#
# Variables (both bearings and every axis tied): turns (integer), gap, bias
# current (with the control-current limit, which equals it), pole area; Kp, Kd,
# Kint, the lead's gain and centre, and one Q for the seven notches.
#
# Objective: the worst-case peak coil voltage over 0-20,000 rpm (sum of the
# harmonic amplitudes of imbalance and runout, the larger of the two bearings
# and axes). Why voltage and not copper loss: the amplifier's voltage is what
# decided the seed's controller (sec. 4.3) and what the baseline violates by a
# factor of 38; copper loss at bias (28 W for both bearings) is modest for a
# vacuum flywheel's bearings and is reported for every candidate
# (actuator.copper_loss_W) so a second study can trade the two (optimize.pareto).
#
# Constraints (optimize.constraints below):
#   - stable at every speed of the closed-loop grid (41 speeds, 500 rpm apart),
#     in the 2200 Hz band (the issue's band: 2 x the controller cut-off), as
#     spectral abscissa <= -0.1 1/s (the housing modes sit at -0.14 1/s). Not
#     as `stability.stable >= 1`: a 0/1 step gives COBYLA's linear constraint
#     models nothing to follow, and neither does the damping ratio of -1 of a
#     statically unstable design (a positive real pole), whereas the abscissa
#     is that pole and falls continuously as Kp or the bias grows. A first run
#     with the step constraint walked into statically unstable designs (low Kp,
#     few turns: low voltage) and never came back;
#   - minimum damping ratio in band >= 0.1 %: the housing's structural modes
#     (0.13 % structural damping, which the bearings do not see) set a floor
#     that no bearing design changes; every mode the loop does move must be
#     better damped than that floor allows to check (this is the honest bound);
#   - ISO 14839-3 sensitivity peak <= 3 (zone A) over the speed range: at
#     20,000 rpm (the full curves) and at 0, 3000, 6000, 10,000 and 16,000 rpm
#     (peak_speeds: the notch turn-on speeds, where |S| peaks over speed, and
#     between; a grid every 2000 rpm gives the same maximum for the start);
#   - voltage margin >= 20 % (peak <= 120 V of the 150 V supply);
#   - displacement <= 0.3 of the catcher clearance (ISO 14839-2 zone A limit);
#   - load capacity >= 90 N: the right bearing carries 55.7 % of the rotor's
#     8.87 kg (mass centre 17 mm from the bearing midpoint, span 300 mm), times
#     1 g of weight plus the seed's 0.8 g maneuver step (L724): 87.2 N, rounded up;
#   - bias flux <= half of saturation (1.5 T).
#
# Search: COBYLA (constraints, derivative-free: the spectral abscissa and the
# voltage peak are non-smooth, so Ipopt with the KS aggregates is the wrong
# tool for a first search) from the hand-tuned start, with an initial step of
# 5 % of each range, at most 120 evaluations, seed 1. With NLopt's default
# step (a quarter of the range) COBYLA's first moves left the feasible region
# for low-voltage, statically unstable or high-sensitivity designs and did not
# return within 120 evaluations (best feasible 33 V). One evaluation takes
# about 5 s on one core (41 closed-loop speeds at 107 modes, 101 disturbance
# speeds, sensitivity), so the study needs about 10-12 minutes: well inside a
# nightly budget (evaluations of an optimisation run one at a time). Acceptance
# (exit code 1 when it fails): a feasible design exists and its peak voltage is
# below the baseline's 5647 V.
#
# Run:  ambsynth run studies/flywheel_codesign.yaml --out /tmp/codesign
# Re-run the optimum alone (e.g. at 160 modes and 81 speeds):
#   ambsynth run studies/flywheel_codesign.yaml --single --out /tmp/best \
#     $(sed 's/^/--set /' /tmp/codesign/best_overrides.txt) \
#     --set numerics.modes=160 --set analyses.closed_loop.speeds.points=81
#
# Results (2026-12-13, this file as committed; 120 evaluations in 16.5 min on
# one core; `summary.json` optimum = evaluation 93; tests/engine/codesign_test.cc
# reruns the study at a CI resolution twice and gets the same rows):
#
#   quantity                          baseline       start (eval 0)  optimum (eval 93)
#   turns / gap / bias / pole area    140 / 0.508 mm / 3.077 A / 6 cm^2   80 / 0.514 mm /
#                                                    same            4.58 A / 4.0 cm^2
#   Kp / Kd / Kint                    8 / 8e-4 s / 80  same          5.88 / 3.05e-4 s / 79.0
#   leads                             3 (18, 4, 6)   1: 6 at 2500    1: 5.36 at 1803 rad/s
#   notch Q                           10             10              11.7
#   Ki (N/A), Ks (N/m), L (mH)        156.6, 8.59e5, 14.3   same     49.6, 4.00e5, 3.1
#   peak coil voltage (V)             5647           73.3            9.43 (margin 94 %)
#   sensitivity peak over 0-20k rpm   -              2.69 (6000)     2.98 (6000 rpm, zone A)
#   displacement / catcher clearance  0.09           0.066           0.136 (zone A)
#   min damping ratio in band         0.13 %         0.13 %          0.13 % (housing)
#   load capacity (N), bias flux      992, 0.35 Bsat  same           662, 0.29 Bsat
#   copper loss at bias, both (W)     27.8           27.8            35.1
#   peak coil current (A), margin     -              4.04, 42 %      5.27, 25 %
#
# What the search did: fewer turns (80, the lower bound) and a smaller pole
# area (4 cm^2, its lower bound) cut the inductance from 14.3 to 3.1 mH, so a
# volt buys far more control current; the bias rises to 4.58 A to keep Ki (and
# the bias flux stays at 0.29 Bsat); Kd falls to its bound and the lead moves
# down to 1803 rad/s (its bound) with more gain. The active limits: the
# sensitivity peak (2.98 against 3, at the 6000 rpm notch turn-on) and the
# bounds of turns, pole area, Kd and lead centre; widening those bounds is the
# next study. The price: copper loss at bias 35 W instead of 28 W, the orbit
# at 14 % of the catcher clearance instead of 7 %, and 25 % current margin.
# Checked at a finer resolution (--single with the optimum, 160 modes, 81
# closed-loop speeds, |S| every 500 rpm): stable at every speed, 9.43 V, |S|
# at most 2.975 (6000 rpm). Without the cascaded notches
# (flywheel_codesign_notches_off.sets) the same design needs 12.3 V (31 %
# more: the seed's direction, far less than its 1000 V against 120 V). Read
# from waterfall.csv at 16,800 rpm (brg_left.x): the notched 6X and 11X-13X
# lines carry 2.5 of the 12.3 V without the notches; the rest is spread over
# the low orders (4X 1.2 V, 1X 1.0 V, 2X and 3X 0.9 V each), which the notches
# leave alone. The seed's loop put far more of its voltage into the notched
# orders.
# Caveat, as for the baseline: 8 retained modes above the band (2.70 kHz and
# up, rotor modes without structural damping) are slightly unstable at every
# speed; the verdict is over the band, as the issue defines it.
# An earlier formulation of this study constrained |S| at 20,000 rpm only and
# turned the tracking notches on at 4000 rpm: its optimum (21.9 V) had |S| of
# 4.5 at 4000 rpm (zone C), which is why |S| is now constrained over speed.
study:
  name: flywheel_codesign
  description: >-
    Flywheel137 AMB co-design: actuator geometry and PID + lead + notch gains
    minimising the worst-case coil voltage under imbalance and runout, subject
    to stability, sensitivity, voltage, displacement, load and flux bounds.
model: {include: ../configs/rotors/flywheel137.yaml}
numerics:
  modes: 107
controllers:
  - include: ../configs/controllers/flywheel_seed002.yaml
    leads:
      - {centre: 2500 rad/s, gain: 6}
    notches:
      - {name: 6X, harmonic: 6, q: 10, on_from: 6000 rpm}
      - {name: 11X, harmonic: 11, q: 10, on_from: 6000 rpm}
      - {name: 12X, harmonic: 12, q: 10, on_from: 6000 rpm}
      - {name: 13X, harmonic: 13, q: 10, on_from: 6000 rpm}
      - {name: f7500, centre: 7500 rad/s, q: 10, on_from: 16000 rpm}
      - {name: f10500, centre: 10500 rad/s, q: 10}
disturbances:
  imbalance:
    - {node: 81, mass: 4.435 kg, eccentricity: 0.635 um, phase: 0 deg}
    - {node: 113, mass: 4.435 kg, eccentricity: 0.635 um, phase: 90 deg}
  runout:
    - {bearings: [brg_left, brg_right], include: ../configs/disturbances/runout_seed002.yaml}
analyses:
  closed_loop: {speeds: {from: 0 rpm, to: 20000 rpm, points: 41}}
  harmonic_response: {speeds: {from: 0 rpm, to: 20000 rpm, points: 101}}
  sensitivity:
    speed: 20000 rpm
    # |S| also at the notch turn-on speeds (the peak of |S| over speed sits
    # there) and between: every 2000 rpm gives the same maximum for the start
    # design (2.69 at 6000 rpm).
    peak_speeds: [0 rpm, 3000 rpm, 6000 rpm, 10000 rpm, 16000 rpm]
optimize:
  algorithm: COBYLA
  max_evaluations: 120
  seed: 1
  initial_step: 0.05  # of each range: a local search from the hand-tuned start
  variables:
    - name: turns
      paths: [model.bearings.brg_left.actuator.turns, model.bearings.brg_right.actuator.turns]
      from: 80
      to: 180
      start: 140
      integer: true
    - name: gap_m
      paths: [model.bearings.brg_left.actuator.gap, model.bearings.brg_right.actuator.gap]
      from: 0.4e-3
      to: 0.7e-3
      start: 0.508e-3
    - name: bias_A
      paths: [model.bearings.brg_left.actuator.bias_current,
              model.bearings.brg_right.actuator.bias_current,
              model.bearings.brg_left.actuator.max_control_current,
              model.bearings.brg_right.actuator.max_control_current]
      from: 2
      to: 5
      start: 3.077
    - name: pole_area_m2
      paths: [model.bearings.brg_left.actuator.pole_area, model.bearings.brg_right.actuator.pole_area]
      from: 4e-4
      to: 8e-4
      start: 6e-4
    - {name: kp, path: controllers.0.kp, from: 4, to: 12, start: 8}
    - {name: kd, path: controllers.0.kd, from: 0.0003, to: 0.0015, start: 0.0008}
    - {name: kint, path: controllers.0.kint, from: 20, to: 200, start: 80}
    - {name: lead_gain, path: controllers.0.leads.0.gain, from: 2, to: 12, start: 6}
    - {name: lead_centre_rad_s, path: controllers.0.leads.0.centre, from: 1800, to: 4000, start: 2500}
    - name: notch_q
      paths: [controllers.0.notches.6X.q, controllers.0.notches.11X.q, controllers.0.notches.12X.q,
              controllers.0.notches.13X.q, controllers.0.notches.f7500.q,
              controllers.0.notches.f10500.q]
      from: 4
      to: 20
      start: 10
  # In units of 100 V (a weighted sum of one term): COBYLA's merit function
  # weighs the objective against the constraint violations, which are scaled
  # to O(1) (engine/sweep.h); in plain volts (5-70 V) the objective outweighed
  # a sensitivity peak of 8 against its bound of 3 and the search stayed
  # infeasible.
  objective:
    direction: minimize
    terms: [{metric: voltage.peak_max_V, weight: 1, scale: 100}]
  constraints:
    - {metric: stability.spectral_abscissa_max_per_s, max: -0.1}
    - {metric: stability.min_damping_ratio, min: 0.001}
    - {metric: sensitivity.peak_max, max: 3}
    - {metric: voltage.margin_min, min: 0.2}
    - {metric: displacement.ratio_max, max: 0.3}
    - {metric: actuator.load_capacity_N, min: 90}
    - {metric: actuator.bias_flux_ratio, max: 0.5}
  acceptance: {feasible: true, objective_max: 56.47}  # the baseline's 5647 V, in 100 V
