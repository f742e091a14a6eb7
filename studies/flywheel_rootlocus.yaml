# The seed's "automated, root-locus-like, computer search" (sec. 4.2, L543-551):
# closed-loop stability of the flywheel baseline over a grid of the controller's
# proportional and derivative gains, Kp 0-80 x Kd 0-0.05 s (the seed's ranges),
# every other block as in flywheel_baseline.yaml (leads, scheduled notches,
# integrator), at three speeds.
#
# Run (about 1-2 min on 2 cores at the default resolution, 9 x 6 = 54 candidates):
#   ambsynth run studies/flywheel_rootlocus.yaml --out /tmp/rootlocus --jobs 2
# Finer: --set sweep.variables.kp.points=41 --set sweep.variables.kd.points=26
# More speeds: --set analyses.closed_loop.speeds.points=11
# A killed run continues with --resume (same --out).
#
# What to expect: stability_map.csv (kp,kd,speed_rpm,spectral_abscissa_per_s,
# min_damping_ratio,stable) and evaluations.csv with the stability metrics per
# candidate; Kp = 0 cannot hold the rotor against the bearings' negative
# stiffness (unstable), the baseline's Kp = 8, Kd = 0.0008 region is stable
# (the seed found Kp 5-15, Kd 1e-4-1e-3). For a true root locus sweep one
# variable: root_locus.csv (tests/engine/rootlocus_test.cc does).
study:
  name: flywheel_rootlocus
  description: Root-locus-like stability scan of the flywheel over Kp x Kd (seed sec. 4.2).
model: {include: ../configs/rotors/flywheel137.yaml}
numerics: {modes: 107}
controllers:
  - include: ../configs/controllers/flywheel_seed002.yaml
    notches:
      - {name: 1X, harmonic: 1, q: 10, on_from: 16000 rpm}
      - {name: 6X, harmonic: 6, q: 10, on_from: 4000 rpm}
      - {name: 11X, harmonic: 11, q: 10, on_from: 4000 rpm}
      - {name: 12X, harmonic: 12, q: 10, on_from: 4000 rpm}
      - {name: 13X, harmonic: 13, q: 10, on_from: 4000 rpm}
      - {name: f7500, centre: 7500 rad/s, q: 10, on_from: 16000 rpm}
      - {name: f10500, centre: 10500 rad/s, q: 10}
analyses:
  closed_loop: {speeds: {from: 0 rpm, to: 20000 rpm, points: 3}}
sweep:
  method: grid
  variables:
    - {name: kp, path: controllers.0.kp, from: 0, to: 80, points: 9}
    - {name: kd, path: controllers.0.kd, from: 0, to: 0.05, points: 6}
