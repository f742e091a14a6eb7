# Model updating through a study's `fit` block (tests/engine/fit_study_test.cc):
# the two support stiffnesses of the 20-element shaft of optimize_small.yaml
# (its disk moved off-centre to node 8, so that swapping a and b changes the
# frequencies: on the symmetric shaft the mirror solution fits equally well)
# recovered from its three lowest distinct natural frequencies (fit_small.csv,
# synthetic: computed at a = 2e6 N/m, b = 5e5 N/m), starting from 1.5e6 and
# 7e5 N/m. Levenberg-Marquardt is local: from 1e6 and 1e6 it stops in another
# minimum near a = 0.95e6, b = 0.99e6 (residuals of a few per cent).
study: {name: fit_small}
model:
  materials: [{name: steel, E: 200 GPa, nu: 0.3, density: 7850 kg/m^3}]
  bodies:
    - {name: shaft, spinning: true, sections: [{length: 0.8 m, outer_diameter: 40 mm, material: steel, elements: 20}]}
  disks: [{node: 8, mass: 8 kg, Id: 0.05 kg*m^2, Ip: 0.09 kg*m^2}]
  springs:
    - {name: a, node: 3, k: 1e6 N/m, c: 100 N*s/m}
    - {name: b, node: 19, k: 1e6 N/m, c: 100 N*s/m}
analyses:
  modal: {speeds: [0 rpm], max_frequency: 800 Hz}
fit:
  data: fit_small.csv
  variables:
    - {name: ka, path: model.springs.a.k, from: 1e5, to: 1e7, start: 1.5e6}
    - {name: kb, path: model.springs.b.k, from: 1e5, to: 1e7, start: 7e5}
  max_iterations: 50
