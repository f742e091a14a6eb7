# The seed's "automated, root-locus-like, computer search" (sec. 4.2, L543-551):
# closed-loop stability of the flagship (studies/flywheel_baseline.yaml: its
# model, its digital controller and notches) over the seed's whole gain range,
# Kp 0-80 x Kd 0-0.05 s on an 81 x 51 grid, at six speeds (0-20,000 rpm):
# 24,786 verdicts, each over every retained mode of the exact sampled-data
# loop, at the retained level and the finer check level.
#
# Run (the seed's whole search; measured 12-21 s wall on an idle 2-core
# machine, 22-40 s CPU, 2026-12-22, the spread between sessions; latest
# 11.9 s wall, 21.7 s CPU):
#   ambsynth run studies/flywheel_rootlocus.yaml --out /tmp/rootlocus --jobs 2
# which is the same as the issue's
#   --set sweep.variables.kp.points=81 --set sweep.variables.kd.points=51
#   --set analyses.closed_loop.speeds.points=6
# A killed run continues with --resume (same --out).
#
# How it is that fast: `verdict: count`. Each candidate's verdict is the
# certified count of unstable closed-loop roots by the argument principle on
# the return difference against a base design at the same speed (analysis/
# stability_count.h): one eigen-decomposition per speed and level, then about
# 150-700 evaluations of a 4 x 4 determinant per candidate instead of an
# eigen-solve; a count whose evidence is not conclusive falls back to the
# eigenvalues of the same loop (none did in this scan). The counts equal the
# eigenvalues of the same reduced loop on every design tested. Close calls:
# a root within damping ratio 1e-3 of the boundary can be on the wrong side
# in the reduced model (README "Counted verdicts": a 1.22 kHz mode the
# truncation moves across the axis). On continuous loops those are decided on
# the full model; this exact sampled-data loop has none, so its close calls
# stay with the reduced model at two levels and a stable verdict reports them
# (stability_map.csv `close_calls`): in the run of 2026-12-22, 33 of the 138
# pairs stable at every speed have one, all on the stable region's edge (the
# highest stable Kd at each Kp, and Kp 6 at Kd 0). The modal basis then
# uses the bearings' Ks as its nominal stiffness, so every candidate shares the
# per-speed plant. There are no eigenvalues: stability_map.csv leaves
# spectral_abscissa_per_s and min_damping_ratio empty, and unstable_modes_max
# is the count of unstable roots. For damping figures run a candidate alone
# (`--single`, or the study with verdict: eigen); a one-variable sweep writes
# the root locus (root_locus.csv) from eigenvalues.
#
# What to expect (the run of 2026-12-22): stable at all six speeds for 138 of
# the 4131 gain pairs, Kp 3-24: Kd 0-0.009 s at Kp 3-4, narrowing to
# 0.001-0.008 s at Kp 7-10, 0.001-0.005 s at Kp 17-19 and 0.002-0.003 s at Kp
# 23-24 (and Kp 2 at Kd 0.009 s only). Kp = 0 cannot hold the rotor against the
# bearings' negative stiffness; Kd = 0 at Kp >= 7 leaves the rigid-body modes
# without phase; above the band large Kd destabilises the rotor's bending
# modes, and Kp above 24 is unstable at every Kd. The seed found Kp 5-15 and Kd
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
  closed_loop: {speeds: {from: 0 rpm, to: 20000 rpm, points: 6}, verdict: count}
sweep:
  method: grid
  variables:
    - {name: kp, path: controllers.0.kp, from: 0, to: 80, points: 81}
    - {name: kd, path: controllers.0.kd, from: 0, to: 0.05, points: 51}
