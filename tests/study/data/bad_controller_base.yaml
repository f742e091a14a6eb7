study: {name: ctrl}
model:
  materials: [{name: steel, E: 200 GPa, nu: 0.3, density: 7850 kg/m^3}]
  bodies:
    - {name: shaft, spinning: true, sections: [{length: 0.5 m, outer_diameter: 50 mm, material: steel, elements: 4}]}
  bearings:
    - name: left
      rotor_node: 1
      include: bearing_xy.yaml
    - name: right
      rotor_node: 5
      include: bearing_xy.yaml
      sensor_x: {node: 5}
controllers:
  - bearings: [left, right]
    kp: 2
    kd: 0.002 s
    cutoff: 1100 Hz
    kint: 10
    tau_int: 50 s
    leads:
      - {centre: 5000 rad/s, gain: 4}
      - {zero: -1000 rad/s, pole: -3000 rad/s, gain: 3}
    notches:
      - {name: 1X, harmonic: 1, q: 10, on_from: 3000 rpm}
      - {name: f8000, centre: 8000 rad/s, q: 10}
analyses:
  closed_loop: {speeds: [0 rpm, 10000 rpm], band: 2000 Hz}
  harmonic_response: {speeds: [1000 rpm, 5000 rpm], clearance: 0.25 mm}
disturbances:
  imbalance:
    - {node: 3, amount: 1e-5 kg*m, phase: 0 deg}
  runout:
    - bearings: [left]
      harmonics:
        - {order: 1, amplitude: 1 um, phase: 0 deg}
        - {order: 2, amplitude: 0.5 um, phase: 30 deg}
