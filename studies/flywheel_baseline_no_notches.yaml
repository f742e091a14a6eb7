# Variant of flywheel_baseline.yaml without its cascaded tracking notches (6X,
# 8X, 11X-13X, 15X, 20X); the fixed notches, which stabilise modes rather than
# trap harmonics, and everything else unchanged: the seed's comparison of coil
# voltage with and without the cascaded notches (sec. 4.3: without them the
# voltage "almost reached 1000 V").
#
# Run (about 80 s on 2 cores):
#   ambsynth run studies/flywheel_baseline_no_notches.yaml --out /tmp/no_notches
#
# What to expect (the run of 2026-12-15; tests/analysis/flywheel_baseline_test.cc
# VoltageTrendsOfTheSeed checks the 20,000 rpm value):
#   peak coil voltage over 0-20,000 rpm   without the tracking notches 209.6 V
#                                         (18,600 rpm), with them (the flagship)
#                                         111.1 V (5800 rpm)
#   at 20,000 rpm                         without 198.3 V, with 98.0 V
# The seed's direction (its "almost 1000 V" without, 70-120 V with): the
# notches take out the lines that dominate this model's spectrum (6X, 8X,
# 11X-13X, 15X, 20X; without them the 150 V amplifier would clip). Stable over
# every retained mode at every speed; |S| at most 2.72 (zone A): without the
# notches' phase lag the loop is a little better damped.
include: flywheel_baseline.yaml
study:
  name: flywheel_baseline_no_notches
  description: The flywheel baseline without its cascaded tracking notches (voltage comparison).
controllers:
  - include: ../configs/controllers/flywheel_seed002.yaml
    kd: 0.0024 s
    notches:
      - {name: f7500, centre: 7500 rad/s, q: 10, on_from: 16000 rpm}
      - {name: f10500, centre: 10500 rad/s, q: 10}
      - {name: f2900, centre: 2.9 kHz, q: 2}
