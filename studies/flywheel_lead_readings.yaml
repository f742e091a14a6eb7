# The `002` seed's lead compensators read two ways, side by side (a list sweep):
# "centre frequencies 10,000, 6630, 7812 rad/s and gains 18, 4, 6" (L565-566)
# as high-/low-frequency gain ratios (18, 4, 6) or as decibels (18, 4, 6 dB =
# ratios 7.94, 1.58, 2.00), each on the seed's Kd = 0.0008 s and on the flagship's
# Kd = 0.0024 s. Everything else is studies/flywheel_baseline.yaml (included):
# the model with rotor damping, the digital controller at 20 kHz, the flagship's
# notches. The sweep sets the lead gains in dB (the controller file reads them
# so), the ratio reading as 20 log10(18, 4, 6) = 25.105, 12.041, 15.563 dB.
#
# Run (about 3 min on 2 cores):
#   ambsynth run studies/flywheel_lead_readings.yaml --out /tmp/leads --jobs 2
#   ambsynth compare /tmp/leads:0 /tmp/leads:1 /tmp/leads:2 /tmp/leads:3 --format csv
#
# What to expect (evaluations.csv; the run of 2026-12-15, 3 min on 2 cores):
#
#   eval  Kd (s)  leads  verdict over every retained mode   |S| peak   coil voltage    controller
#                                                                      max / 20k rpm   peak gain
#   0     0.0008  dB     stable at 21 speeds                6.0 (D)    66 / 62 V       4.1x at 2.2 kHz
#   1     0.0008  ratio  unstable at 3 speeds (4 modes)     -          - (14 speeds    56x at 5.6 kHz
#                                                                      unstable)
#   2     0.0024  dB     stable at 21 speeds (the flagship) 2.90 (A)   111 / 98 V      7.4x at 5.5 kHz
#   3     0.0024  ratio  unstable at 19 speeds (4 modes)    -          - (93 speeds)   101x at 5.6 kHz
#
# (controller peak gain: controller.gain_peak_ratio, the first axis's chain as
# the sampled loop sees it at 20,000 rpm, its largest gain over its gain at
# 10 Hz; for the analog chain without notches the ratio reading gives 74x at
# 5.5 kHz, the dB reading 6x.) The ratio reading's unstable modes are the
# rotor's bending modes at 2.7-3.2 kHz, which its high-frequency gain reaches
# (damping ratio down to -1 %); no steady state exists at those speeds, so no
# voltage or sensitivity is reported for them. With the dB reading the loop is
# stable with either Kd and the coil voltage at 20,000 rpm is 62-98 V, the
# order of the seed's "about 120 V" (L751-753); the dominant line is 1X with the
# seed's Kd and 4X with the flagship's (the seed: 2X-9X, L632-633). The choice
# of dB for the flagship rests on this, on the seed's 1100 Hz cut-off "due to
# noise amplification" (L555-557) and on its controller Bode plot "decreasing
# steeply" after 13X = 4.3 kHz (L697-698), which the ratio reading's 6.75 kHz
# lead pole contradicts (../configs/controllers/flywheel_seed002.yaml).
include: flywheel_baseline.yaml
study:
  name: flywheel_lead_readings
  description: >-
    The seed's leads read as gain ratios and as decibels, on the seed's and the
    flagship's Kd: stability over every retained mode, sensitivity, coil voltage
    and the controller's high-frequency gain.
sweep:
  method: list
  variables:
    - {name: kd, path: controllers.0.kd}
    - {name: lead1_db, path: controllers.0.leads.0.gain}
    - {name: lead2_db, path: controllers.0.leads.1.gain}
    - {name: lead3_db, path: controllers.0.leads.2.gain}
  list:
    - {kd: 0.0008, lead1_db: 18, lead2_db: 4, lead3_db: 6}                 # 0: seed Kd, dB
    - {kd: 0.0008, lead1_db: 25.105, lead2_db: 12.041, lead3_db: 15.563}   # 1: seed Kd, ratio
    - {kd: 0.0024, lead1_db: 18, lead2_db: 4, lead3_db: 6}                 # 2: flagship (dB)
    - {kd: 0.0024, lead1_db: 25.105, lead2_db: 12.041, lead3_db: 15.563}   # 3: flagship Kd, ratio
