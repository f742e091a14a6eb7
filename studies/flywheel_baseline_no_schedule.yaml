# Variant of flywheel_baseline.yaml with the notch schedule removed: every notch
# of the seed's controller is on at every speed (tracking notches are left out
# only at standstill, where their centre would be 0 Hz).
#
# Run:  ambsynth run studies/flywheel_baseline_no_schedule.yaml --out /tmp/no_schedule
#
# What to expect: stability.csv unstable from 1000 to 15,000 rpm (stable at 0 and
# 16,000-20,000 rpm): the tracking notches sweep through the rotor-stator modes
# at low speed and the 1X notch through this model's 1X crossings (6999-13,568
# rpm); campbell.csv labels the unstable modes brg_*.controller (notch poles),
# damping ratios down to -3.7 %. This is the seed's observation that "at low
# rotation speed with all the notches turned on, some of the modes become
# unstable" (L573-578), which its schedule avoids (flywheel_baseline.yaml).
study:
  name: flywheel_baseline_no_schedule
  description: The flywheel baseline with all notches on at all speeds (no schedule).
model: {include: ../configs/rotors/flywheel137.yaml}
numerics: {modes: 160}
controllers:
  - include: ../configs/controllers/flywheel_seed002.yaml
    notches:
      - {name: 1X, harmonic: 1, q: 10}
      - {name: 6X, harmonic: 6, q: 10}
      - {name: 11X, harmonic: 11, q: 10}
      - {name: 12X, harmonic: 12, q: 10}
      - {name: 13X, harmonic: 13, q: 10}
      - {name: f7500, centre: 7500 rad/s, q: 10}
      - {name: f10500, centre: 10500 rad/s, q: 10}
analyses:
  closed_loop: {speeds: {from: 0 rpm, to: 20000 rpm, points: 21}}
