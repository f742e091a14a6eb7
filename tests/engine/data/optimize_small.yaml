# A one-variable optimisation for the engine tests: the bearing stiffness `a` of
# the 20-element shaft of sweep_small.yaml that maximises the first natural
# frequency subject to f1 <= 30 Hz (so the optimum is f1 = 30 Hz exactly,
# reached at a unique stiffness because f1 rises monotonically with k).
study: {name: optimize_small}
model:
  materials: [{name: steel, E: 200 GPa, nu: 0.3, density: 7850 kg/m^3}]
  bodies:
    - {name: shaft, spinning: true, sections: [{length: 0.8 m, outer_diameter: 40 mm, material: steel, elements: 20}]}
  disks: [{node: 11, mass: 8 kg, Id: 0.05 kg*m^2, Ip: 0.09 kg*m^2}]
  springs:
    - {name: a, node: 3, k: 1e6 N/m, c: 100 N*s/m}
    - {name: b, node: 19, k: 1e6 N/m, c: 100 N*s/m}
analyses:
  modal: {speeds: [0 rpm], max_frequency: 800 Hz}
optimize:
  algorithm: COBYLA
  max_evaluations: 200
  variables:
    - {name: ka, path: model.springs.a.k, from: 2e5, to: 2e7, start: 1e6}
  objective: {metric: modal.f1_hz, direction: maximize}
  constraints:
    - {metric: modal.f1_hz, max: 30}
