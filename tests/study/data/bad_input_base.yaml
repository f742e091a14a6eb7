study:
  name: badbase
  description: valid base study that the bad-input table mutates line by line
model:
  name: two-body
  materials:
    - name: steel
      E: 211 GPa
      nu: 0.3
      density: 7810 kg/m^3
    - name: aluminium
      E: 70 GPa
      G: 26 GPa
      density: 2700 kg/m^3
  bodies:  # shaft: nodes 1-11 (1 + 6 + 4 elements); housing: nodes 12-14 (1 + 2)
    - name: shaft
      spinning: true
      mass: consistent
      sections:
        - length: 300 mm
          outer_diameter: 20 mm
          inner_diameter: 5 mm
          material: steel
          elements: 6
        - length: 200 mm
          outer_diameter: 30 mm
          material: steel
          elements: 4
    - name: housing
      mass: lumped
      sections:
        - length: 0.5 m
          outer_diameter: 120 mm
          inner_diameter: 100 mm
          material: aluminium
          elements: 2
  disks:
    - node: 7
      mass: 2 kg
      Id: 0.01 kg*m^2
      Ip: 0.02 kg*m^2
    - node: 11
      material: steel
      outer_diameter: 80 mm
      inner_diameter: 30 mm
      width: 10 mm
  point_masses:
    - node: 13
      mass: 1.5 kg
  springs:
    - name: brgA
      node: 1
      to: 12
      k: 1e6 N/m
      c: 100 N*s/m
    - name: brgB
      node: 11
      to: 14
      k: 5000 lbf/in
    - name: mount
      node: 13
      to: ground
      k: 1e7 N/m
  constraints:
    - node: 12
      dofs: [a, b]
numerics:
  modes: 40
  check_modes: 20
analyses:
  modal:
    speed: 0 rpm
    max_frequency: 2000 Hz
  campbell:
    speeds: {from: 0 rpm, to: 20000 rpm, points: 5}
    max_frequency: 500 Hz
  critical_speeds:
    harmonics: [1]
  ucs_map:
    springs: [brgA, brgB]
    stiffness: {from: 1e5 N/m, to: 1e8 N/m, points: 4, scale: log}
