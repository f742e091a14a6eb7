# overhung001_5disk_openloop: Campbell diagram, synchronous critical speeds and modes at rest of the `001`
# seed's 5-disk overhung rotor (model: configs/rotors/overhung001_5disk.yaml; journals pinned, i.e. held
# at zero displacement by the paper's feedback-linearising control).
# What it shows: the first five forward/backward critical speeds against the paper's Table 4 (the table
#   with % differences is in the model file's header), the Campbell diagram of the paper's Figure 10, and
#   the mode shapes at rest.
# Run:    ambsynth run studies/overhung001_5disk_openloop.yaml --out /tmp/seed_out
# Expect: critical_speeds.csv (1X), rpm: BW 1474.4, FW 1490.0, BW 11328.6, FW 13848.1, BW 21048.7,
#         FW 22213.0, BW 32559.4, FW 35803.3, BW 36242.6, FW 40884.6. Table 4: 1471, 1490, 11488, 13598,
#         21123, 22078, 32754, 35237, 36478, 40298 (all within 2 %).
#         modes.csv at 0 rpm: forward/backward pairs at 24.702, 207.322, 358.902, 567.119, 621.517 and
#         992.336 Hz (155.21, 1302.64, 2255.05, 3563.31, 3905.10, 6235.03 rad/s). The 7th pair (1842 Hz) is
#         above the 1000 Hz band.
#         campbell.csv: 12 tracked branches up to 1500 Hz over 0-45000 rpm; the 6th pair does not cross
#         1X in the range. No warnings.
# Checked by tests/analysis/seed_models_test.cc (SeedOverhung001.*).
study:
  name: overhung001_5disk_openloop
  description: >-
    Seed 001 overhung rotor, 5-disk lumped model (Tables 3-4): open-loop Campbell diagram and 1X critical
    speeds with the journals held at zero displacement, 0-45000 rpm; modes at rest
model:
  include: ../configs/rotors/overhung001_5disk.yaml
analyses:
  modal: {speed: 0 rpm, max_frequency: 1000 Hz}
  campbell:
    speeds: {from: 0 rpm, to: 45000 rpm, points: 91}
    max_frequency: 1500 Hz
  critical_speeds: {harmonics: [1]}
