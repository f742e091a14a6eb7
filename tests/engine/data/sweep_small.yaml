# A fast 200-evaluation grid sweep for the engine tests: a 20-element shaft on
# two bearings (springs), first modes at 0 rpm against the two stiffnesses.
study: {name: sweep_small}
model:
  materials: [{name: steel, E: 200 GPa, nu: 0.3, density: 7850 kg/m^3}]
  bodies:
    - {name: shaft, spinning: true, sections: [{length: 0.8 m, outer_diameter: 40 mm, material: steel, elements: 20}]}
  disks: [{node: 11, mass: 8 kg, Id: 0.05 kg*m^2, Ip: 0.09 kg*m^2}]
  springs:
    - {name: a, node: 3, k: 1e6 N/m, c: 100 N*s/m}
    - {name: b, node: 19, k: 1e6 N/m, c: 100 N*s/m}
analyses:
  modal: {speeds: [0 rpm, 6000 rpm], max_frequency: 800 Hz}
sweep:
  method: grid
  variables:
    - {name: ka, path: model.springs.a.k, from: 2e5, to: 2e7, points: 20, scale: log}
    - {name: kb, path: model.springs.b.k, from: 2e5, to: 2e7, points: 10, scale: log}
