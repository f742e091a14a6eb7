# Co-design of the flywheel's magnetic bearings and controller (the `002` seed's
# "automated, computer search" of sec. 4.2, done as a constrained optimisation
# over actuator geometry and controller together), from the flagship
# (studies/flywheel_baseline.yaml: its model with rotor damping, its digital
# controller at 20 kHz with the leads read in dB, Kd 0.0024 s and its notches).
#
# Variables (both bearings and every axis tied): turns (integer), gap, bias
# current (with the control-current limit, which equals it), pole area; Kp, Kd,
# Kint, the first lead's gain (dB; the seed's strongest, centred at 10,000
# rad/s), one Q for the seven tracking notches and the Q of the 2.9 kHz rotor
# notch.
#
# Objective: the worst-case peak coil voltage over 0-20,000 rpm (sum of the
# harmonic amplitudes of imbalance and the seed's 23-harmonic runout, the larger
# of the two bearings and axes): the amplifier's voltage is what decided the
# seed's controller (sec. 4.3). Copper loss is reported for every candidate
# (actuator.copper_loss_W) for a second study to trade (optimize.pareto).
#
# Constraints (optimize.constraints below):
#   - stable over every retained mode at every speed of the closed-loop grid
#     (21 speeds, the sampled-data loop): no unstable mode (stability.
#     unstable_modes_max <= 0) and minimum damping ratio >= 0.1 % (the housing's
#     structural modes, 0.13 %, which the bearings do not see, set a floor; the
#     ratio gives COBYLA a continuous measure, the count the verdict);
#   - ISO 14839-3 sensitivity peak <= 3 (zone A) at 20,000 rpm and at the notch
#     turn-on speeds and low speed (peak_speeds), where |S| peaks over speed;
#   - voltage margin >= 20 % (peak <= 120 V of the 150 V supply);
#   - the coil current rating: bias + peak control current <= the coil's 7 A
#     (current.margin_min >= 0; the amplifier's 10 A is higher);
#   - the seed's force-current factor Ki = 156.58 N/A per bearing per axis
#     (L208) within 1 % (155.0-158.2 N/A): the search may reshape the actuator
#     but not change what the seed's gains mean;
#   - displacement <= 0.3 of the catcher clearance (ISO 14839-2 zone A limit);
#   - load capacity >= 90 N: the right bearing carries 55.7 % of the rotor's
#     8.87 kg (mass centre 17 mm from the bearing midpoint, span 300 mm), times
#     1 g of weight plus the seed's 0.8 g maneuver step (L724): 87.2 N, rounded up;
#   - bias flux <= half of saturation (1.5 T).
#
# Search: COBYLA (constraints, derivative-free: the verdict, the voltage peak and
# the sensitivity peak are non-smooth) from the flagship, with an initial step
# of 5 % of each range, at most 80 evaluations, seed 1 (a larger step walked
# into statically unstable or high-sensitivity designs in earlier studies and
# did not return). One evaluation takes about 23 s on one core (21 closed-loop
# speeds of the sampled-data loop at 107 modes, 41 disturbance speeds, |S| at 8
# speeds), the study about 30 minutes: a nightly job. Acceptance (exit code 1
# when it fails): a feasible design below the flagship's 111 V.
#
# Run:  ambsynth run studies/flywheel_codesign.yaml --out /tmp/codesign
# Re-run the optimum alone, e.g. at 160 modes and 41 closed-loop speeds:
#   ambsynth run studies/flywheel_codesign.yaml --single --out /tmp/best \
#     --set-file studies/flywheel_codesign_optimum.sets \
#     --set numerics.modes=160 --set analyses.closed_loop.speeds.points=41 \
#     --set analyses.harmonic_response.speeds.points=101
#
# Results (2026-12-15, this file as committed; 80 evaluations in 31 min on one
# core; summary.json optimum = evaluation 78, its best_overrides.txt is
# flywheel_codesign_optimum.sets; tests/engine/codesign_test.cc reruns the study
# at a CI resolution twice and gets the same rows):
#
#   quantity                          flagship (eval 0)               optimum (eval 78)
#   turns / gap / bias / pole area    140 / 0.508 mm / 3.077 A / 6 cm^2   97 / 0.402 mm /
#                                                                     4.80 A / 5.10 cm^2
#   Kp / Kd / Kint                    8 / 0.0024 s / 80               4.88 / 0.0031 s / 85.0
#   lead 1 gain, notch Q, rotor Q     18 dB, 10, 2                    10 dB, 12.0, 1.0
#   Ki (N/A), Ks (N/m), L (mH)        156.6, 8.59e5, 14.3             157.2, 1.69e6, 7.3
#   peak coil voltage (V)             109.4 (41 speeds)               30.7 (margin 80 %)
#   sensitivity peak over speed       2.90 (6000 rpm)                 2.99 (6000 rpm, zone A)
#   stability                         every retained mode, 21 speeds  the same
#   peak coil current (A), margin     4.17, 40 % of the 7 A rating    5.52, 21 %
#   displacement / catcher clearance  0.074                           0.107 (zone A)
#   load capacity (N), bias flux      992, 0.35 Bsat                  843, 0.47 Bsat
#   copper loss at bias, both (W)     27.8                            46.8 (5.8 A/mm^2)
#
# What the search did: a smaller gap (0.402 mm, at its bound) and fewer turns
# with a higher bias keep the seed's Ki while halving the inductance (7.3 mH), so
# a volt buys twice the control current; the doubled negative stiffness
# (1.69e6 N/m) is met with a lower Kp (4.88) and more Kd; the strongest lead
# falls to its 10 dB bound and the rotor notch widens to Q = 1 (its bound):
# less controller gain above 1 kHz, where the runout harmonics live. The active
# limits: |S| (2.99 at the 6000 rpm notch turn-on), the bounds of gap, lead gain
# and rotor-notch Q, and the bias flux (0.47 of 0.5) and current density (5.8
# of 6 A/mm^2) close behind. The price: copper loss at bias 47 W instead of
# 28 W, the orbit at 11 % of the catcher clearance instead of 7 %, and 21 %
# current margin instead of 40 %; the gap (0.402 mm) still exceeds the catcher
# clearance (0.254 mm), so the rotor lands on the catchers first.
# Re-checked at a finer resolution (--single, 160 modes with the 200-mode check
# level, 41 closed-loop speeds, 101 disturbance speeds; and |S| every 500 rpm):
# stable over every retained mode at every speed, 31.6 V at most, |S| at most
# 2.99 (6000 rpm; 2.57-2.95 elsewhere). Without the cascaded tracking notches
# (flywheel_codesign_notches_off.sets) the same design needs 49.1 V (60 % more,
# at 19,000 rpm: 6X 4.4 V, 15X 4.4 V, 4X 3.7 V, 20X 3.6 V), the seed's
# direction.
#
# Earlier versions of this study (recorded in the git history) optimised the
# in-band verdict only, with the leads read as ratios: their optimum had
# unstable rotor modes above the band once every retained mode was counted.
study:
  name: flywheel_codesign
  description: >-
    Flywheel137 AMB co-design: actuator geometry and PID + lead + notch gains
    minimising the worst-case coil voltage under imbalance and runout, subject
    to stability over every retained mode, sensitivity, voltage, coil current
    rating, the seed's Ki, displacement, load and flux bounds.
model: {include: ../configs/rotors/flywheel137.yaml}
numerics:
  modes: 107
controllers:
  - include: ../configs/controllers/flywheel_seed002.yaml
    kd: 0.0024 s
    notches:
      - {name: 6X, harmonic: 6, q: 10, on_from: 6000 rpm}
      - {name: 11X, harmonic: 11, q: 10, on_from: 6000 rpm}
      - {name: 12X, harmonic: 12, q: 10, on_from: 6000 rpm}
      - {name: 13X, harmonic: 13, q: 10, on_from: 6000 rpm}
      - {name: 8X, harmonic: 8, q: 10, on_from: 8000 rpm}
      - {name: 15X, harmonic: 15, q: 10, on_from: 9000 rpm}
      - {name: 20X, harmonic: 20, q: 10, on_from: 9000 rpm}
      - {name: f7500, centre: 7500 rad/s, q: 10, on_from: 16000 rpm}
      - {name: f10500, centre: 10500 rad/s, q: 10}
      - {name: f2900, centre: 2.9 kHz, q: 2}
disturbances:
  imbalance:
    - {node: 81, mass: 4.435 kg, eccentricity: 0.635 um, phase: 0 deg}
    - {node: 113, mass: 4.435 kg, eccentricity: 0.635 um, phase: 90 deg}
  runout:
    - {bearings: [brg_left, brg_right], include: ../configs/disturbances/runout_seed002.yaml}
analyses:
  closed_loop: {speeds: {from: 0 rpm, to: 20000 rpm, points: 21}}
  harmonic_response: {speeds: {from: 0 rpm, to: 20000 rpm, points: 41}}
  sensitivity:
    speed: 20000 rpm
    # |S| at the notch turn-on speeds (where its peak over speed sits) and at
    # low speed.
    peak_speeds: [2000 rpm, 4000 rpm, 6000 rpm, 8000 rpm, 9000 rpm, 12000 rpm, 16000 rpm]
optimize:
  algorithm: COBYLA
  max_evaluations: 80
  seed: 1
  initial_step: 0.05  # of each range: a local search from the flagship design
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
    - {name: kd, path: controllers.0.kd, from: 0.0015, to: 0.004, start: 0.0024}
    - {name: kint, path: controllers.0.kint, from: 20, to: 200, start: 80}
    - {name: lead1_db, path: controllers.0.leads.0.gain, from: 10, to: 24, start: 18}
    - name: notch_q
      paths: [controllers.0.notches.6X.q, controllers.0.notches.11X.q, controllers.0.notches.12X.q,
              controllers.0.notches.13X.q, controllers.0.notches.8X.q, controllers.0.notches.15X.q,
              controllers.0.notches.20X.q]
      from: 4
      to: 20
      start: 10
    - {name: rotor_notch_q, path: controllers.0.notches.f2900.q, from: 1, to: 4, start: 2}
  # In units of 100 V (a weighted sum of one term): COBYLA's merit function
  # weighs the objective against the constraint violations, which are scaled
  # to O(1) (engine/sweep.h).
  objective:
    direction: minimize
    terms: [{metric: voltage.peak_max_V, weight: 1, scale: 100}]
  constraints:
    - {metric: stability.unstable_modes_max, max: 0}
    - {metric: stability.min_damping_ratio, min: 0.001}
    - {metric: sensitivity.peak_max, max: 3}
    - {metric: voltage.margin_min, min: 0.2}
    - {metric: current.margin_min, min: 0}
    - {metric: actuator.ki_N_per_A, min: 155.0, max: 158.2}
    - {metric: displacement.ratio_max, max: 0.3}
    - {metric: actuator.load_capacity_N, min: 90}
    - {metric: actuator.bias_flux_ratio, max: 0.5}
  acceptance: {feasible: true, objective_max: 1.11}  # the flagship's 111 V, in 100 V
