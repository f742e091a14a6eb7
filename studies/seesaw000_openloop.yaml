# seesaw000_openloop: open-loop modes of the `000` see-saw beam (model: configs/rotors/seesaw000.yaml).
# What it shows: the rigid pitch mode and the bending modes below 1000 Hz of the beam that the thesis text
#   describes (0.5 x 0.04 x 0.003 m steel bar pinned at its centre). They are compared with the thesis's
#   Tables 2.1/2.2 in the model file's header. They do NOT match: modes 2 and 4 come out about half the
#   thesis values.
# Run:    ambsynth run studies/seesaw000_openloop.yaml --out /tmp/seed_out
# Expect: modes.csv at 0 rpm: the rigid pitch mode at 0 Hz first, then 40.48, 177.40, 253.39, 574.13 and
#         708.39 Hz, all with whirl "mixed" (planar, non-spinning). Thesis Table 2.1: 0, 78.9, 171.4, 479.0,
#         622.7 Hz. ambsynth may list the rigid mode twice, as a round-off pair of real eigenvalues
#         lambda = +-3e-3 1/s with damping ratio +1 and -1. That is one mode, not an instability.
#         summary.json: 81 nodes, 324 DOF, 161 free DOF (y and pitch at 81 nodes, minus the pin),
#         beam mass 0.462 kg (the thesis quotes 0.9394 kg).
# Checked by tests/analysis/seed_models_test.cc (SeedSeesaw000.*).
study:
  name: seesaw000_openloop
  description: >-
    Seed 000 see-saw beam (Jayanth thesis): open-loop modes at rest up to 1000 Hz, for comparison with
    thesis Tables 2.1/2.2
model:
  include: ../configs/rotors/seesaw000.yaml
analyses:
  modal: {speed: 0 rpm, max_frequency: 1000 Hz}
