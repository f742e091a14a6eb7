# The flywheel baseline with the `002` seed's controller exactly as published,
# notch schedule included (1X on from 8000 rpm, 7500 rad/s on from 16,000 rpm,
# the other notches always on): what the seed's values give on this
# representative model.
#
# Run:  ambsynth run studies/flywheel_seed002_exact.yaml --out /tmp/seed_exact
#
# What to expect: stability.csv unstable at 1000-2000 rpm and 8000-15,000 rpm,
# stable elsewhere; the unstable modes are notch poles (campbell.csv label
# brg_*.controller). Why, and the adjusted schedule that is stable over the
# whole range: the header of flywheel_baseline.yaml.
study:
  name: flywheel_seed002_exact
  description: The flywheel closed loop with the seed's controller and notch schedule unchanged.
model: {include: ../configs/rotors/flywheel137.yaml}
numerics: {modes: 160}
controllers:
  - {include: ../configs/controllers/flywheel_seed002.yaml}
analyses:
  closed_loop: {speeds: {from: 0 rpm, to: 20000 rpm, points: 21}}
