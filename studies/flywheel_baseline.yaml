# Closed-loop baseline of the representative 137-node flywheel (seed paper 002,
# Lei & Palazzolo, J. Sound Vib. 314 (2008) 19-38, sec. 4). The README's example.
#
# What it shows: ../configs/rotors/flywheel137.yaml (stator, inside-out CFRP rotor,
# housing; 548 DOF) on its two magnetic bearings (../configs/bearings/
# flywheel137_amb.yaml: Ki = 156.58 N/A per bearing per axis, Ks = 0.859e6 N/m,
# 14.3 mH coils, 2 kHz current loops, 7874 V/m sensors with 10 kHz bandwidth)
# under the seed's controller (../configs/controllers/flywheel_seed002.yaml: PID
# Kp 8, Kd 0.0008 s, Kint 80, tau_int 50 s, cut-off 1100 Hz, three leads, seven
# Q = 10 notches) with the notch schedule adjusted below. The closed loop has
# 1192 states (2 x 548 structural + per bearing axis 2 current-loop, 1 sensor and
# 21 controller states at 20,000 rpm). Analyses: closed-loop Campbell and
# stability at 21 speeds 0-20,000 rpm, ISO 14839-3 sensitivity, loop gain,
# dynamic compliance and two named frequency responses at 20,000 rpm, and the
# imbalance + runout response (waterfall, voltage and displacement margins) at
# 101 speeds.
#
# The seed ties gains to stiffness by Keff = Kp Gsen GPA KI - |Kpos| (L554-555);
# the bearing file chooses Gsen = 7874 V/m and GPA = 0.5418 A/V so that Kp = 6
# gives its 17,977 lb/in (read in lb/in; its "148,256 N/m" cannot hold the rotor
# against the motor's negative stiffness, see the model file).
#
# Run (from the repository root; about 7 s on 2 idle cores):
#   ambsynth run studies/flywheel_baseline.yaml --out /tmp/flywheel_baseline
#
# What the seed's exact values give (studies/flywheel_seed002_exact.yaml, the seed's
# controller and schedule unchanged): unstable at 1000-2000 rpm and 8000-15,000
# rpm. Causes, read from campbell.csv (label column):
#  (1) the tracking 6X, 11X, 12X, 13X notches, which the seed leaves on at all
#      speeds, sweep through the rotor-stator modes (131-149 Hz) at 600-1500 rpm;
#      the notch poles then go unstable (labelled brg_*.controller, damping ratio
#      down to -3.7 % at 1000 rpm);
#  (2) the 1X notch, on from 8000 rpm in the seed, meets this model's
#      rotor-stator modes, whose 1X crossings lie at 6999-13,568 rpm (the seed's
#      lay below 5000 rpm; see the model file): unstable 8000-15,000 rpm.
#  Before the model had structural damping, (3) the assembly's backward tilt
#  (2 Hz) and the stator's second bending (1222 Hz, swept by 11X near 7000 rpm)
#  were also marginally unstable (-1e-4 and -0.24 %): they were undamped.
# Changes, within the seed's structure, and why:
#  - (3): structural damping in the model (0.5 % at the first bending/first mode
#    of stator and housing, 50 N s/m end-plate mounts; model file header), which
#    every flywheel study now uses;
#  - (1): the tracking 6X, 11X, 12X and 13X notches on from 4000 rpm (the seed
#    already turns its 1X and 7500 rad/s notches off below 4000 rpm, L570-571);
#  - (2): the 1X notch on from 16,000 rpm, above this model's last 1X crossing
#    (13,568 rpm, forward conical) with the notch width (10 %) clear of it.
# The gains, leads and the fixed notches are the seed's.
#
# What to expect:
#  - stability.csv: stable at all 21 speeds; spectral abscissa <= -0.14 1/s
#    (the undamped-but-for-0.13 % housing modes, which the bearings do not see);
#    highest stable modal frequency 2285 Hz (seed Table 1: 1734-1743 Hz).
#  - summary.json: closed_loop.states 1192; max_convergence_change about 1e-2
#    between 107 and 160 retained modes (at modes near the band's top); the
#    verdict is the same at both levels (tests/analysis/flywheel_baseline_test.cc).
#  - sensitivity_peaks.csv: peaks 1.84 (left) and 1.56 (right) at 324 Hz, zone A;
#    sensitivity.csv, loop_gain.csv (L = 1/S - 1, other loops closed),
#    compliance.csv (bearing displacement per unit force at the rotor node) and
#    bode_controller.csv at 20,000 rpm.
#  - frequency_response.csv: the two named pairs below.
#  - Above the band: at every speed 18-22 retained modes between 2.75 and 11 kHz
#    are unstable (stability.csv unstable_above_band, a run warning). They are
#    outside the verdict by the seed's own criterion (its Table 1 "maximum stable
#    modal frequency" of 1734-1743 Hz means its loop had unstable modes above that
#    too), but they are real for this model: the three leads, read as unit-DC-gain
#    leads, reach a high-frequency gain of 18 x 4 x 6 = 432. A low-pass in the
#    chain (tried: 1.5-3 kHz, second order) destabilises the rigid modes near
#    250 Hz instead; fixing this is a design question for the optimisation.
#  - Disturbance response (101 speeds, imbalance + 23 runout harmonics):
#    waterfall.csv, voltage_margin.csv, current_margin.csv, displacement_margin.csv.
#    Peak coil voltage 5647 V at 9600 rpm (20X = 3.2 kHz next to the unstable
#    3.20 kHz mode above the band: not a physical steady state) and 1301 V at
#    20,000 rpm (15X), against the 150 V supply: margin -36.6. The orbits stay in
#    zone A (at most 9 % of the 254 um catcher clearance). Without the notches
#    (flywheel_baseline_no_notches.yaml): 1757 V peak, 1665 V at 20,000 rpm.
#    The seed's design stayed within its amplifier's limits; this representative
#    bearing (14.3 mH coils) with the seed's lead gains does not, by far.
#    With notches 5647 V, without 1757 V: the opposite of the seed's direction
#    (its "almost 1000 V" without against 70-120 V with) over the range, though
#    at 20,000 rpm the notches do lower it (1301 against 1665 V). The 5647 V
#    peak sits next to an unstable mode above the band (20X at 9600 rpm meets
#    the 3.20 kHz mode), where no steady state exists. On a loop designed for
#    the voltage, the seed's direction holds: the co-designed bearing and
#    controller (studies/flywheel_codesign.yaml, its optimum in
#    flywheel_codesign_optimum.sets) need 9.43 V with the notches and 12.3 V
#    without (flywheel_codesign_notches_off.sets), 31 % more; the notched 6X and
#    11X-13X lines carry 2.5 V of the 12.3 V (that study's header).
#  - studies/flywheel_baseline_no_schedule.yaml: every notch on at every speed:
#    unstable from 1000 to 15,000 rpm, the seed's low-speed instability (L573-578).
study:
  name: flywheel_baseline
  description: >-
    Flywheel137 on its two magnetic bearings with the seed's PID + lead + notch
    controller (notch schedule adjusted to this model): closed-loop Campbell and
    stability 0-20,000 rpm, ISO 14839-3 sensitivity at 20,000 rpm.
model: {include: ../configs/rotors/flywheel137.yaml}
numerics:
  modes: 160  # 107/160 modes: in-band eigenvalues agree to ~1e-2, verdicts identical
controllers:
  - include: ../configs/controllers/flywheel_seed002.yaml
    notches:
      - {name: 1X, harmonic: 1, q: 10, on_from: 16000 rpm}
      - {name: 6X, harmonic: 6, q: 10, on_from: 4000 rpm}
      - {name: 11X, harmonic: 11, q: 10, on_from: 4000 rpm}
      - {name: 12X, harmonic: 12, q: 10, on_from: 4000 rpm}
      - {name: 13X, harmonic: 13, q: 10, on_from: 4000 rpm}
      - {name: f7500, centre: 7500 rad/s, q: 10, on_from: 16000 rpm}
      - {name: f10500, centre: 10500 rad/s, q: 10}
disturbances:
  # Seed L614-616: imbalance e = 0.635 um at rotor nodes 81 and 113, 90 deg apart.
  # The eccentricity is taken of half the rotor's mass per plane (8.87 kg / 2), so
  # each plane carries U = 4.435 kg x 0.635 um = 2.82e-6 kg m (together the whole
  # rotor at e = 0.635 um: ISO 1940 grade G1.3 at 20,000 rpm).
  imbalance:
    - {node: 81, mass: 4.435 kg, eccentricity: 0.635 um, phase: 0 deg}
    - {node: 113, mass: 4.435 kg, eccentricity: 0.635 um, phase: 90 deg}
  # Seed Table 2 (23 harmonics), the same track at both bearings' sensors.
  runout:
    - {bearings: [brg_left, brg_right], include: ../configs/disturbances/runout_seed002.yaml}
analyses:
  closed_loop: {speeds: {from: 0 rpm, to: 20000 rpm, points: 21}}
  harmonic_response: {speeds: {from: 0 rpm, to: 20000 rpm, points: 101}}
  sensitivity: {speed: 20000 rpm}
  frequency_response:
    speed: 20000 rpm
    frequencies: {from: 1 Hz, to: 5 kHz, points: 300, scale: log}
    pairs:
      - {input: force.n81.x, output: node81.x}           # rotor at the left bearing
      - {input: runout.brg_left.x, output: voltage.brg_left.x}  # coil volts per metre of runout
