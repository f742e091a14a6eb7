# The flywheel with the `002` seed's controller exactly as published
# (../configs/controllers/flywheel_seed002.yaml: Kd 0.0008 s, its seven notches
# and its schedule: 1X on from 8000 rpm, 7500 rad/s on from 16,000 rpm, the
# others always on), on the flagship's model (rotor damping, the digital
# implementation at 20 kHz, the leads read in dB): what the seed's values give
# on this representative model.
#
# Run (about 10 s):  ambsynth run studies/flywheel_seed002_exact.yaml --out /tmp/seed_exact
#
# What to expect (tests/analysis/flywheel_baseline_test.cc
# SeedExactControllerIsUnstableWhereItsNotchesMeetThisModel): unstable at 16 of
# 21 speeds, 1000-3000 and 8000-20,000 rpm, stable at 0 and 4000-7000 rpm. The
# unstable modes are notch poles (stability.csv worst_mode_label
# brg_*.controller): below 3000 rpm the tracking notches sit on the rigid-body
# modes (damping ratio down to -11.4 % at 155 Hz, 1000 rpm); from 8000 rpm the
# 1X notch's poles next to the rigid-body modes below it (-8.6 % at 121 Hz,
# 8000 rpm; -3.5 % at 299 Hz, 20,000 rpm). Why, and the flagship's changes:
# the header of flywheel_baseline.yaml.
study:
  name: flywheel_seed002_exact
  description: The flywheel closed loop with the seed's controller and notch schedule unchanged.
model: {include: ../configs/rotors/flywheel137.yaml}
numerics: {modes: 160}
controllers:
  - {include: ../configs/controllers/flywheel_seed002.yaml}
analyses:
  closed_loop: {speeds: {from: 0 rpm, to: 20000 rpm, points: 21}}
