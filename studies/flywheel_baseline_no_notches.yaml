# Variant of flywheel_baseline.yaml without the cascaded notches (every other
# controller block, the model and the disturbances unchanged): the seed's
# comparison of coil voltage with and without notches (sec. 4.3: without them
# the voltage "almost reached 1000 V").
#
# Run:  ambsynth run studies/flywheel_baseline_no_notches.yaml --out /tmp/no_notches
#
# What to expect (voltage_margin.csv, summary.json `voltage`), against the
# baseline with notches:
#   peak coil voltage over 0-20,000 rpm  without notches 1757 V (17,400 rpm)
#                                        with notches    5647 V (9600 rpm)
#   at 20,000 rpm                        without 1665 V, with 1301 V
# At the operating speed the notches lower the voltage (the seed's direction,
# far less than the seed's), but over the range the baseline's peak is higher:
# at 9600 rpm its 20X runout harmonic (3.2 kHz) excites a closed-loop mode at
# 3.20 kHz that is unstable (above the 2200 Hz stability band; stability.csv
# unstable_above_band), so that "steady state" is not physical. Both are far
# above the 150 V supply: the representative bearing (14.3 mH coils) and the
# seed's leads (read as unit-DC-gain leads, high-frequency gain 18 x 4 x 6 = 432)
# amplify the high runout harmonics; see the header of flywheel_baseline.yaml.
# Stability: the loop without notches is stable in the band at every speed.
study:
  name: flywheel_baseline_no_notches
  description: The flywheel baseline without the cascaded notch filters (voltage comparison).
model: {include: ../configs/rotors/flywheel137.yaml}
numerics:
  modes: 160  # 107/160 modes: in-band eigenvalues agree to ~1e-2, verdicts identical
controllers:
  - include: ../configs/controllers/flywheel_seed002.yaml
    notches: []  # the cascaded notches removed
disturbances:
  # Seed L614-616: imbalance e = 0.635 um at rotor nodes 81 and 113, 90 deg apart.
  # The eccentricity is taken of half the rotor's mass per plane (8.87 kg / 2), so
  # each plane carries U = 4.435 kg x 0.635 um = 2.82e-6 kg m (together the whole
  # rotor at e = 0.635 um: ISO 1940 grade G1.3 at 20,000 rpm).
  imbalance:
    - {node: 81, mass: 4.435 kg, eccentricity: 0.635 um, phase: 0 deg}
    - {node: 113, mass: 4.435 kg, eccentricity: 0.635 um, phase: 90 deg}
  # Seed Table 2 (23 harmonics), the same track at both bearings' sensors.
  runout:
    - {bearings: [brg_left, brg_right], include: ../configs/disturbances/runout_seed002.yaml}
analyses:
  closed_loop: {speeds: {from: 0 rpm, to: 20000 rpm, points: 21}}
  harmonic_response: {speeds: {from: 0 rpm, to: 20000 rpm, points: 101}}
  sensitivity: {speed: 20000 rpm}
  frequency_response:
    speed: 20000 rpm
    frequencies: {from: 1 Hz, to: 5 kHz, points: 300, scale: log}
    pairs:
      - {input: force.n81.x, output: node81.x}           # rotor at the left bearing
      - {input: runout.brg_left.x, output: voltage.brg_left.x}  # coil volts per metre of runout
