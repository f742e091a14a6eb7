# Benchmark sweep for the evaluator cache (tests/benchmarks/bench_sweep.cc):
# the flywheel baseline's closed loop at 3 speeds over 8 controller-only
# candidates (Kd x Kint: the structure and the modal basis are reused) or, with
# --set sweep.variables.0.path=controllers.0.kp and suitable values, over Kp
# (the basis stiffness changes: only the structure is reused).
study: {name: cache_flywheel}
model: {include: ../../../configs/rotors/flywheel137.yaml}
numerics: {modes: 107}
controllers:
  - include: ../../../configs/controllers/flywheel_seed002.yaml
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
    - {name: kd, path: controllers.0.kd, from: 0.0006, to: 0.0012, points: 4}
    - {name: kint, path: controllers.0.kint, values: [40, 80]}
