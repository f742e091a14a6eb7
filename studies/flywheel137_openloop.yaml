# Open-loop rotordynamics of the representative 137-node C-Vehicle flywheel
# (seed paper 002, Lei & Palazzolo, J. Sound Vib. 314 (2008) 19-38, sec. 3).
#
# What it shows: the structure of ../configs/rotors/flywheel137.yaml (stator
# 1-71, rotor 72-126, housing 127-137; 548 DOF) with the magnetic bearings
# (../configs/bearings/flywheel137_amb.yaml) reduced to their equivalent PD law,
# i.e. springs/dampers of 3.148e6 N/m and 133.6 N s/m, and the motor-generator's
# negative stiffness: the paper's "open-loop study" (its Figs. 4-6): natural
# frequencies at 0 and 20,000 rpm, the Campbell diagram 0-25,000 rpm, 1X critical
# speeds, and the undamped critical speed map against the bearing stiffness.
#
# Run (from the repository root; about 2.5 s on 2 idle cores, UCS map ~half):
#   ambsynth run studies/flywheel137_openloop.yaml --out /tmp/flywheel_out
#
# What to expect (see the model file's header for the match against the paper):
#   - modes.csv at 0 rpm: 3.84 Hz (rotor+stator translating together on the
#     100 lbf/in end-plate springs), 5.68 Hz (the same assembly tilting),
#     131.1 Hz (rotor bouncing against the stator on the bearings), 148.6 Hz
#     (rotor tilting against the stator: the highest rigid-body mode, conical;
#     paper 148.6 Hz), 549.3 Hz (first bending mode: stator bending; paper
#     549.16 Hz), then the housing on its mounts (1125 Hz), the stator's second
#     bending (1209 Hz) and the housing rocking (1384 Hz). All 0 rpm modes are double
#     (isotropic), reported as backward/forward members.
#   - campbell.csv: the conical pair splits with speed: the forward conical mode
#     rises 148.6 -> 274.2 Hz at 20,000 rpm -> 314.1 Hz at 25,000 rpm (gyroscopic
#     stiffening, paper L385-390); the backward branch falls (between 0 and
#     ~5000 rpm it exchanges character with the backward cylindrical mode, so the
#     mode tracked from 148.6 Hz ends at 135.1 Hz and the conical-shaped backward
#     mode is the one at 90.6 Hz at 20,000 rpm). The assembly tilt splits too:
#     forward 5.68 -> 23.4 Hz, backward 5.68 -> 1.15 Hz at 20,000 rpm. The first
#     bending mode stays at 549.3 Hz (speed invariant: the stator does not spin).
#   - critical_speeds.csv (1X): 231/231 rpm (assembly translation), 328 rpm
#     (assembly tilt, backward), 355 rpm (assembly tilt, forward: the conical
#     1X crossing "well below 4000 rpm", paper L380-384), then the rotor-stator
#     modes at 6999 (backward conical), 8004/8175 (cylindrical) and 13,568 rpm
#     (forward conical, possible because Ip/It < 1, paper L611-612). The first
#     bending mode is crossed only at ~32,950 rpm, beyond 25,000 rpm (L384-385).
#   - ucs_map.csv: the 8 lowest synchronous critical speeds against the
#     stiffness of both bearings. The grid starts at 5e5 N/m because below
#     2k = 875,634 N/m (k < 4.38e5 N/m) the motor's negative stiffness makes the
#     suspension statically unstable and ambsynth writes no rows for such k (it
#     warns for each); note that this excludes the paper's other reading of
#     Keff, 148,256 N/m. The rotor-stator critical speeds rise with k (7215,
#     8288, 8463, 13,982 rpm at the grid point 3.34e6 N/m); at exactly the model's
#     3.148e6 N/m the map agrees with the damped Campbell values within 0.5 %
#     (checked in tests/analysis/flywheel137_test.cc). The four lowest rows
#     (assembly modes, 231-355 rpm) do not depend on the bearings.
#   - Warnings: the three "element(s) shorter than 0.25 of the outer diameter"
#     warnings are expected: the paper's 137-node topology puts 5-10 mm elements on
#     79-420 mm tubes. They only add very high modes; the modal basis handles them
#     (backward errors ~1e-16).
study:
  name: flywheel137_openloop
  description: >-
    Open-loop modal, Campbell, 1X critical speed and UCS analysis of the
    representative 137-node / 548-DOF inside-out flywheel of seed paper 002
    (magnetic bearings as their equivalent PD springs of 17,977 lbf/in, motor-generator -5000 lbf/in).
model: {include: ../configs/rotors/flywheel137.yaml}
numerics:
  # 60 retained modes keep the in-band eigenvalues converged to ~1e-5 between
  # the 40- and 60-mode levels. The default for a 1000 Hz band (22 modes) gave a
  # 1.3e-2 change on the forward conical mode at 25,000 rpm and a warning; the
  # refined eigenvalues were exact either way (backward error ~1e-16).
  modes: 60
analyses:
  modal: {speeds: [0 rpm, 20000 rpm], max_frequency: 1500 Hz}
  campbell: {speeds: {from: 0 rpm, to: 25000 rpm, points: 26}, max_frequency: 1000 Hz}
  critical_speeds: {harmonics: [1]}
  ucs_map:
    springs: [brg_left, brg_right]
    stiffness: {from: 5e5 N/m, to: 1e9 N/m, points: 25, scale: log}
    critical_speeds: 8
