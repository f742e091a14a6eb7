# Model updating of the representative flywheel (configs/rotors/flywheel137.yaml)
# towards the `002` seed's published open-loop frequencies, through a study's
# `fit` block (Ceres least squares; engine/sweep.h RunFit): the steel's Young's
# modulus (stator spindle, housing) and the bearings' equivalent proportional
# gain Kp (both bearings tied by a wildcard path) against the highest
# rigid-body mode (148.6 Hz) and the first bending mode (549.16 Hz) at 0 rpm
# (data/flywheel_seed002_modes.csv). The model starts 0.009 Hz and 0.093 Hz
# off (its header); two data, two parameters, so the fit takes the residuals
# to zero. tests/engine/fit_flywheel_test.cc does the same fit through the
# library and checks the modulus against the closed-form (549.16/549.253)^2.
#
# Run:  ambsynth run studies/flywheel_fit.yaml --out /tmp/flywheel_fit   (about 5 s)
# Expect (summary.json `fit`): E = 199.93 GPa, Kp = 6.0006, residuals ~1e-12
# (55 model evaluations, 11 Ceres iterations; the rotor's material damping,
# added to the model since, shifts the damped frequencies by parts in 1e7);
# best_overrides.txt holds the fitted values for other studies (--set-file).
study:
  name: flywheel_fit
  description: The flywheel model fitted to the seed's published 148.6 Hz and 549.16 Hz.
model: {include: ../configs/rotors/flywheel137.yaml}
analyses:
  modal: {speeds: [0 rpm], max_frequency: 700 Hz}
fit:
  data: data/flywheel_seed002_modes.csv
  variables:
    - {name: E_steel_Pa, path: model.materials.steel.E, from: 150e9, to: 250e9, start: 200e9}
    - {name: kp, path: model.bearings.*.equivalent_pd.kp, from: 3, to: 12, start: 6}
  max_iterations: 30
