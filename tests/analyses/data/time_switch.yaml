# Test study of the time_simulation module (tests/analyses/time_simulation_test.cc):
# the machine of time_steady.yaml with its shaft not spinning (no gyroscopic
# or circulatory terms, so the speed only moves the controller's notch
# schedule) and two fixed notches that a speed table switches: n2500 on at
# 3000 rpm, n2000 off at 4000 rpm. A 200 N load at the disk from t = 0 has
# settled (to about 1e-8) at 2000 rpm before the speed rises through the
# switches. With `runout: true` (tests) the sensor runout of time_steady.yaml
# drives the loop instead.
study: {name: time_switch, description: "a speed table across notch schedule switches"}
include: time_steady.yaml
model:
  bodies:
    - name: shaft
      spinning: false
      damping: {ratio: 0.02, at: 700 Hz}
      sections:
        - {length: 0.8 m, outer_diameter: 40 mm, material: steel, elements: 20}
numerics:
  modes: 40  # as in SteadyStateEqualsTheHarmonicResponse: a closer reduction
disturbances:
  imbalance: []   # a shaft that does not spin carries none; the runout stays
controllers:
  - kp: 3
    kd: 0.004 s
    tau_p: 0.16 ms
    tau_d: 0.11 ms
    notches:
      - {name: n2500, centre: 2500 Hz, q: 3, on_from: 3000 rpm}
      - {name: n2000, centre: 2000 Hz, q: 3, on_to: 4000 rpm}
analyses:
  closed_loop: {speeds: [2000 rpm, 3500 rpm, 5000 rpm]}
  harmonic_response: {speeds: [5000 rpm]}
  time_simulation:
    speed: {time: [0 s, 0.4 s, 0.41 s, 0.5 s, 0.51 s, 0.6 s],
            speed: [2000 rpm, 2000 rpm, 3500 rpm, 3500 rpm, 5000 rpm, 5000 rpm]}
    duration: 0.6 s
    output_step: 0.25 ms
    imbalance: false
    runout: false
    inputs:
      - {signal: force.n15.y, step: 200 N, at: 0 s}
    outputs: [disp.left.y, disp.right.y, command.left.y, node15.y]
