# A small test rig: a 5 kg mass on one magnetic bearing (x and y), elastically
# held by a thin beam to ground, and beside it, not connected to it, a spinning
# Jeffcott wheel: a 1 kg disk at the middle of a 200 mm, 10 mm steel shaft fixed
# at both ends, with internal (rotating) damping beta = 1e-4 s and an external
# damper of 20 N s/m at the disk. The wheel's forward whirl goes unstable above
# Omega = wn (1 + ce / ci) ~ 16,000 rpm (wn ~ 237 Hz, ci = beta k ~ 235 N s/m),
# and the loop cannot see it: a gain-stabilised unstable mode above the band
# (tests/study/exclusion_test.cc). Below 16,000 rpm everything is stable.
study: {name: amb_rig, description: "AMB rig plus an uncoupled spinning Jeffcott wheel"}
model:
  name: rig
  materials:
    - {name: steel, E: 200 GPa, nu: 0.3, density: 7850 kg/m^3}
  bodies:
    - name: rotor
      spinning: false
      sections: [{length: 100 mm, outer_diameter: 5 mm, material: steel, elements: 1}]
    - name: wheel
      spinning: true
      damping: {beta: 1e-4 s}
      sections: [{length: 200 mm, outer_diameter: 10 mm, material: steel, elements: 2}]
  point_masses: [{node: 1, mass: 5 kg}]
  disks: [{node: 4, mass: 1 kg}]
  springs: [{name: wheel_damper, node: 4, to: ground, c: 20 N*s/m}]
  constraints:
    - {node: 1, dofs: [a, b]}
    - {node: 2, type: fixed}
    - {node: 3, type: fixed}
    - {node: 5, type: fixed}
  bearings:
    - name: amb
      rotor_node: 1
      actuator:
        turns: 120
        gap: 0.5 mm
        pole_area: 3 cm^2
        pole_angle: 22.5 deg
        bias_current: 2 A
        winding: {resistance: 0.8}
      amplifier: {gain: 0.6 A/V, bandwidth: 1500 Hz}
      sensor: {gain: 8000 V/m, bandwidth: 5000 Hz}
controllers:
  - {kp: 3, kd: 0.004 s, tau_p: 0.16 ms, tau_d: 0.11 ms}
analyses:
  closed_loop: {speeds: [0 rpm, 20000 rpm], band: 100 Hz}
