# The flagship: the representative 137-node flywheel of seed paper 002 (Lei &
# Palazzolo, J. Sound Vib. 314 (2008) 19-38, sec. 4; "Lnnn" = line of the seed
# text) on its two magnetic bearings under the seed's controller, implemented
# digitally. The README's example.
#
# Run (from the repository root; about 70 s on 2 idle cores):
#   ambsynth run studies/flywheel_baseline.yaml --out /tmp/flywheel_baseline
#
# The machine (every value's rationale is in its file):
#  - ../configs/rotors/flywheel137.yaml: stator, inside-out CFRP rotor, housing,
#    548 DOF; stator and housing with 0.5 % structural damping; the rotor with
#    rotating material damping (loss factor 0.01 at 2.9 kHz, with its
#    circulatory term); the rotor's equivalent shear modulus G = 5 GPa sets its
#    bending modes (2.7-3.2 kHz in the loop).
#  - ../configs/bearings/flywheel137_amb.yaml: Ki = 156.58 N/A (the seed's),
#    Ks = 0.859e6 N/m, 14.3 mH coils, 2 kHz current loops behind a 12.5 us PWM
#    delay, 7874 V/m sensors with 10 kHz bandwidth, 150 V / 10 A amplifiers,
#    7 A coil rating, 254 um catcher clearance.
#  - ../configs/controllers/flywheel_seed002.yaml: the seed's PID (Kp 8, Kint
#    80, tau_int 50 s, cut-off 1100 Hz) and leads (10,000, 6630, 7812 rad/s),
#    the lead gains 18, 4, 6 read in dB (the evidence: that file's header and
#    studies/flywheel_lead_readings.yaml), Tustin-discretised at 20 kHz with a
#    25 us computation delay.
#
# Changed from the seed's controller here, and why (each shown by a variant):
#  - Kd 0.0024 s instead of 0.0008 s: on this representative bearing the seed's
#    Kd leaves the rigid-body modes (124-274 Hz) so little phase at the ~180 Hz
#    crossover that |S| = 6.0 (zone D; flywheel_lead_readings.yaml, evaluation
#    0); 0.0024 s gives zone A at every speed. Higher still raises the coil voltage (the
#    derivative gain amplifies the high runout harmonics) and destabilises the
#    rotor's bending modes.
#  - A fixed notch at 2.9 kHz, Q = 2, on the rotor's bending modes (2.7-3.2
#    kHz): with Kd above about 0.0016 s they go unstable through the
#    controller's gain there. The seed's two fixed notches "stabilise the modes
#    adjacent to" 1193 and 1671 Hz in its model (L562-563); this is the same
#    measure for this model's modes. The seed's 7500 and 10,500 rad/s notches
#    stay as given.
#  - No 1X notch: in this model every schedule of it (from 8000 rpm as the
#    seed, or from 16,000 rpm) turns its own poles unstable next to the
#    rigid-body modes it sits above (damping ratio -6 % at 8000 rpm, -3 % at
#    16,000 rpm); the imbalance and 1X runout it would remove cost 6 V at
#    20,000 rpm (the seed: the 1X harmonic "falls into the flat area of the
#    frequency response", L694-697).
#  - Tracking notches chosen as the seed chose its own, "based on the control
#    output signal spectrum" (L626-628), from this model's waterfall: the
#    seed's 6X, 11X, 12X, 13X plus 8X, 15X and 20X (this model's largest lines,
#    the seed's runout Table 2 having 0.5 um at 20X and 0.44 um at 15X), on from
#    6000 rpm (6X-13X), 8000 rpm (8X) and 9000 rpm (15X, 20X): at 4000 rpm, where
#    the earlier schedule turned them on, 6X-13X sit in the crossover (|S| 3.7).
#    The seed turns its notches on at 4000, 8000 and 16,000 rpm (L570-573).
#  The gains Kp, Kint, the cut-off, the lead centres and gains, Q = 10 and the
#  fixed notches are the seed's. studies/flywheel_seed002_exact.yaml runs the
#  seed's controller unchanged (unstable at 16 of 21 speeds, notch poles).
#
# What to expect (the run of 2026-12-15; tests/analysis/flywheel_baseline_test.cc
# asserts these with stated tolerances):
#  - closed loop: 1220 states (2 x 548 structural, per bearing axis 3 coil and
#    sensor states, 27 controller states and 1 delay line); the verdict is taken
#    from the exact sampled-data loop (444 states: 160 structural modes, the
#    plant sampled with its hold and delays, the Tustin controllers), checked
#    against a 200-mode finer level (same verdict, no undecided mode, backward
#    errors below 1e-16); SciPy's eigenvalues of the exported model agree to
#    1e-12 (CTest export_scipy).
#  - stable over every retained mode at all 21 speeds 0-20,000 rpm, nothing
#    excluded. The least damped mode is the housing's 1125 Hz mode at 0.13 %
#    (its own structural damping: the bearings do not see it); the rotor's
#    bending modes at 2.7-3.3 kHz have 0.3-3 % damping and |L| of -11.9 dB or
#    less around them (gain-stabilised, closed_loop_modes.csv).
#  - ISO 14839-3: zone A at all 20 speeds (20,000 rpm and every 1000 rpm), peak
#    2.90 at 6000 rpm (right bearing, 171 Hz; where the notches switch on),
#    1.83-1.95 at 20,000 rpm; there the phase margin is 31.5-32.1 deg at one
#    gain crossing (~180 Hz), the disk margin 0.53-0.57 (+-4.7 to 5.1 dB,
#    +-30 to 32 deg), and the low-frequency gain margin -12.9 dB (the loop
#    around the negative stiffness tolerates a gain loss of 12.9 dB).
#  - imbalance + the seed's 23 runout harmonics at 173 speeds: a steady state
#    at every speed; coil voltage at most 111.1 V at 5800 rpm (26 % margin to
#    the 150 V amplifier), 98.0 V at 20,000 rpm (the seed: about 120 V,
#    L751-753; the largest lines 4X 14 V, 14X 11 V, 17X and 3X 9 V, 7X 8 V, 2X
#    7 V: the seed's dominant 2X-9X, L632-633, with this model's high orders
#    beside them); coil current at most 4.18 A (40 % below the 7 A rating);
#    orbits at most 7 % of the catcher clearance (zone A).
#  - API 617 (api617.csv) against the operating range, which is the seed's
#    operating speed of 20,000 rpm (L68, L357-358; the seed names no lower
#    operating speed, and calls its critical speeds below 5000 rpm "away from
#    the normal operating region by a large margin", L596-598). Ten peaks of
#    the imbalance response on this study's grid (4 rpm over 184-400 rpm, so
#    that every half-power band holds 4 or more grid speeds): at the right
#    bearing 9992 rpm (AF 2.94) and 10,103 rpm at its rotor node (AF 3.10),
#    their margin to 20,000 rpm 98-100 % of the critical speed (as API 617
#    measures it) where 5.2-6.4 % is required; and the housing on its mounts
#    (rotor and stator moving together) at 223-231 rpm (AF 8.9-14.2) and
#    355-357 rpm (AF 8.8-9.0), 5500-8600 % below the operating speed where at
#    most 16 % is required. Two of the low ones are shoulders of the bearings'
#    relative motion (nanometres; 341 and 353 rpm) that rise again towards the
#    next peak before falling to half power: no AF, judged against the
#    largest margin any AF requires (16 %), and met. On the former 200 rpm
#    grid these peaks were under-resolved (AF 1.2-1.5 read for 8-14). Every
#    margin met.
#    Flown lower, e.g. discharged to half speed (operating_range 10,000-20,000
#    rpm), the 10,000 rpm peak would sit at the bottom of the range and fail
#    (separation margin 0.1 % against 5.2 %).
#  - the seed's trends (tests: FlywheelBaseline.VoltageTrendsOfTheSeed): at
#    20,000 rpm Kp = 2 with Kint = 20 needs 69.8 V (the seed: 70 V) against
#    98.0 V at Kp = 8 (ratio 1.40; the seed's 120/70 = 1.71); without the
#    cascaded tracking notches (flywheel_baseline_no_notches.yaml) 198 V at
#    20,000 rpm and 210 V over the range (the seed: "almost 1000 V").
#
# Seed numbers the model meets: the rigid check (67, 124, 125, 274 Hz), the
# highest rigid-body mode 148.6 Hz and the first bending 549 Hz (the model file);
# Ki = 156.58 N/A; Keff at Kp = 6 read in lb/in; the closed-loop size (over 1096
# states); stability over 0-20,000 rpm; the ~120 V coil voltage order at
# 20,000 rpm, the 70 V at Kp = 2, and the directions of both voltage trends.
# Seed numbers given up, and why:
#  - the static step-load numbers (0.8 g: 109.2/12.7 um with the integrator,
#    119/104 um without, L735-758): 104 um of static deflection under 0.8 g at
#    Kp = 8 means a stiffness of 8.1e6 N/m (2 x 4.48e6 - 0.88e6) carrying 841 N,
#    a rotor of about 107 kg, while the seed's own rigid check (124.5 Hz at the
#    same Keff) gives 8.9 kg; the model keeps the modal check (its frequencies
#    decide stability) and so cannot also meet the step loads;
#  - the "maximum stable modal frequency" of 1734-1743 Hz (Table 1): every
#    retained mode here is stable, up to 36 kHz;
#  - the seed's Kd = 0.0008 s, its 1X notch and its notch schedule (above), and
#    its dominant harmonics list (this model also has large 14X-20X lines);
#  - the rotor's own bending modes: the paper gives no rotor data; with G = 5
#    GPa they sit at 2.7-3.2 kHz and need the 2.9 kHz notch.
study:
  name: flywheel_baseline
  description: >-
    Flywheel137 on its two magnetic bearings under the seed's PID + lead + notch
    controller, digital at 20 kHz, leads read in dB, Kd and the notches retuned to
    this model: closed-loop stability over every retained mode 0-20,000 rpm, ISO
    14839-3 sensitivity at 20 speeds, imbalance + runout coil voltage at 173 speeds.
model: {include: ../configs/rotors/flywheel137.yaml}
numerics:
  modes: 160  # finer check level 200 modes: same verdicts, no undecided mode
controllers:
  # The seed's controller with the changes above (Kd, the notch schedule, the
  # 2.9 kHz notch), in its own file so that other studies of this design
  # (flywheel_step_load.yaml) use the same one.
  - include: ../configs/controllers/flywheel_flagship.yaml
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
  harmonic_response:
    # Every 200 rpm, and every 4 rpm over 184-400 rpm, where the housing-mount
    # peaks are sharp (AF up to 15: half-power bands of 16-40 rpm), 10 rpm
    # over 410-590 rpm.
    speeds:
      from: 0 rpm
      to: 20000 rpm
      points: 101
      refine: [{from: 184 rpm, to: 400 rpm, points: 55}, {from: 410 rpm, to: 590 rpm, points: 19}]
    # The seed's operating speed (L68, L357-358); it names no lower one (header).
    operating_range: {from: 20000 rpm, to: 20000 rpm}
  sensitivity:
    speed: 20000 rpm
    peak_speeds: {from: 1000 rpm, to: 19000 rpm, points: 19}
  frequency_response:
    speed: 20000 rpm
    frequencies: {from: 1 Hz, to: 5 kHz, points: 300, scale: log}
    pairs:
      - {input: force.n81.x, output: node81.x}           # rotor at the left bearing
      - {input: runout.brg_left.x, output: voltage.brg_left.x}  # coil volts per metre of runout
