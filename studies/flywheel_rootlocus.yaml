# The seed's "automated, root-locus-like, computer search" (sec. 4.2, L543-551):
# closed-loop stability of the flagship (studies/flywheel_baseline.yaml: its
# model, its digital controller and notches) over a grid of the proportional
# and derivative gains, at three speeds (0, 10,000, 20,000 rpm), the verdict
# over every retained mode of the sampled-data loop.
#
# Run (about 2 min on 2 cores at the default resolution, 9 x 11 = 99 candidates
# over Kp 0-16 x Kd 0-0.005 s):
#   ambsynth run studies/flywheel_rootlocus.yaml --out /tmp/rootlocus --jobs 2
# The seed's whole ranges, Kp 0-80 x Kd 0-0.05 s (slow: about 0.4 s per speed
# and candidate):
#   --set sweep.variables.kp.to=80 --set sweep.variables.kd.to=0.05 (and points)
# More speeds: --set analyses.closed_loop.speeds.points=11
# A killed run continues with --resume (same --out).
#
# What to expect (the run of 2026-12-15): stability_map.csv (kp,kd,speed_rpm,
# spectral_abscissa_per_s,min_damping_ratio,stable) and evaluations.csv with the
# stability metrics per candidate. Stable at all three speeds for Kp 4-16 with
# Kd 0.0005-0.0045 s (at Kp 4-6 also with Kd = 0, the leads giving the phase);
# Kp = 0 cannot hold the rotor against the bearings' negative stiffness (8
# unstable modes), Kp = 2 not against the motor's (one real pole); Kd = 0 at
# Kp >= 8 leaves the rigid-body modes without phase, and Kd = 0.005 s at Kp >= 14
# destabilises the rotor's bending modes. The seed found Kp 5-15 and Kd
# 0.0001-0.001 (its gains in its own units). For a true root locus sweep one
# variable: root_locus.csv (tests/engine/rootlocus_test.cc does).
study:
  name: flywheel_rootlocus
  description: Root-locus-like stability scan of the flywheel over Kp x Kd (seed sec. 4.2).
model: {include: ../configs/rotors/flywheel137.yaml}
numerics: {modes: 107}
controllers:  # the flagship's (flywheel_baseline.yaml), Kp and Kd swept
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
analyses:
  closed_loop: {speeds: {from: 0 rpm, to: 20000 rpm, points: 3}}
sweep:
  method: grid
  variables:
    - {name: kp, path: controllers.0.kp, from: 0, to: 16, points: 9}
    - {name: kd, path: controllers.0.kd, from: 0, to: 0.005, points: 11}
