# Test study of the time_simulation module (tests/analyses/time_simulation_test.cc):
# the machine of time_step.yaml with the actuators' nonlinear force and flux
# linkage. A 0.5 gn ground acceleration deflects the rotor by about 55 um at
# the left bearing (0.11 of its 0.5 mm gap); once it has settled, a -10 V
# step injected at the left y controller input drives that coil onto its
# +150 V supply (pulling the rotor up, towards the centre: +10 V would pull
# it further down, onto the lower pole).
study: {name: time_flux, description: "a coil on its supply at an off-centre rotor"}
include: time_step.yaml
analyses:
  time_simulation:
    speed: 0 rpm
    duration: 254 ms
    output_step: 0.01 ms
    tolerances: {relative: 1e-9}
    actuator: nonlinear
    saturation: {voltage: true}
    inputs:
      - {signal: acceleration.y, step: 0.5 gn, at: 0 s}
      - {signal: inject.left.y, step: -10 V, at: 250 ms}
    outputs: [disp.left.y, current.left.y, voltage.left.y]
