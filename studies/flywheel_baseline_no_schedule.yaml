# Variant of flywheel_baseline.yaml with the notch schedule removed: every notch
# of the flagship's controller is on at every speed (tracking notches are left
# out only at standstill, where their centre would be 0 Hz).
#
# Run (about 10 s on 2 cores):
#   ambsynth run studies/flywheel_baseline_no_schedule.yaml --out /tmp/no_schedule
#
# What to expect (tests/analysis/flywheel_baseline_test.cc
# NoScheduleIsUnstableAtLowSpeed): stability.csv unstable at 1000 and 2000 rpm,
# up to 12 unstable modes at one speed, the worst a notch pole at 167 Hz
# (brg_left.x.controller, damping ratio -11.2 % at 2000 rpm): at low speed the
# tracking notches sit on the rigid-body modes (6X at 1000 rpm = 100 Hz ... 20X
# = 333 Hz). Stable from 3000 rpm on. This is the seed's observation that "at
# low rotation speed with all the notches turned on, some of the modes become
# unstable" (L573-578), which the flagship's schedule avoids.
study:
  name: flywheel_baseline_no_schedule
  description: The flywheel baseline with all notches on at all speeds (no schedule).
model: {include: ../configs/rotors/flywheel137.yaml}
numerics: {modes: 160}
controllers:
  - include: ../configs/controllers/flywheel_seed002.yaml
    kd: 0.0024 s
    notches:
      - {name: 6X, harmonic: 6, q: 10}
      - {name: 11X, harmonic: 11, q: 10}
      - {name: 12X, harmonic: 12, q: 10}
      - {name: 13X, harmonic: 13, q: 10}
      - {name: 8X, harmonic: 8, q: 10}
      - {name: 15X, harmonic: 15, q: 10}
      - {name: 20X, harmonic: 20, q: 10}
      - {name: f7500, centre: 7500 rad/s, q: 10}
      - {name: f10500, centre: 10500 rad/s, q: 10}
      - {name: f2900, centre: 2.9 kHz, q: 2}
analyses:
  closed_loop: {speeds: {from: 0 rpm, to: 20000 rpm, points: 21}}
