# overhung001_3disk_openloop: Campbell diagram, synchronous critical speeds and modes at rest of the `001`
# seed's 3-disk overhung rotor (model: configs/rotors/overhung001_3disk.yaml; journals pinned, i.e. held
# at zero displacement by the paper's feedback-linearising control).
# What it shows: the first three forward/backward critical speeds against the paper's Table 2 (the table
#   with % differences is in the model file's header), the Campbell diagram of the paper's Figure 4, and the
#   mode shapes at rest.
# Run:    ambsynth run studies/overhung001_3disk_openloop.yaml --out /tmp/seed_out
# Expect: critical_speeds.csv (1X), rpm: BW 1408.1, FW 1422.1, BW 11062.0, FW 13475.0, BW 20201.1,
#         FW 21136.4. Table 2: 1416, 1429, 11220, 13254, 20302, 21075 (all within 2 %).
#         modes.csv at 0 rpm: forward/backward pairs at 23.585, 201.534, 343.198, 880.062 Hz
#         (148.19, 1266.28, 2156.38, 5529.59 rad/s). Damping ratio 2.1 % on the first pair (alpha =
#         1.5 N s/m at the disk), ~1e-4 or less on the others.
#         campbell.csv: 8 tracked branches (4 per whirl direction), mode ids stable over 0-30000 rpm; the
#         4th pair (~880 Hz) does not cross 1X below 30000 rpm. No warnings.
# Checked by tests/analysis/seed_models_test.cc (SeedOverhung001.*).
study:
  name: overhung001_3disk_openloop
  description: >-
    Seed 001 overhung rotor, 3-disk lumped model (Tables 1-2): open-loop Campbell diagram and 1X critical
    speeds with the journals held at zero displacement, 0-30000 rpm; modes at rest
model:
  include: ../configs/rotors/overhung001_3disk.yaml
analyses:
  modal: {speed: 0 rpm, max_frequency: 1000 Hz}
  campbell:
    speeds: {from: 0 rpm, to: 30000 rpm, points: 61}
    max_frequency: 1000 Hz
  critical_speeds: {harmonics: [1]}
