# Closed-loop baseline of the representative 137-node flywheel (seed 002, sec. 4).
study:
  name: flywheel_baseline
  description: >-
    Flywheel137 on its two magnetic bearings with the seed's PID + lead + notch
    controller: closed-loop Campbell and stability 0-20,000 rpm, ISO 14839-3
    sensitivity at 20,000 rpm.
model: {include: ../configs/rotors/flywheel137.yaml}
controllers:
  - {include: ../configs/controllers/flywheel_seed002.yaml}
analyses:
  closed_loop: {speeds: {from: 0 rpm, to: 20000 rpm, points: 21}}
  sensitivity: {speed: 20000 rpm}
