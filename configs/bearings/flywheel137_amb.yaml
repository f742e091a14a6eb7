# Radial magnetic bearing of the representative 137-node flywheel (seed 002):
# actuator, amplifier and sensors, one per bearing (both bearings are alike).
# The model file (configs/rotors/flywheel137.yaml) places it between the stator
# and the rotor: `{name: brg_left, rotor_node: 81, stator_node: 16, include: ...}`.
#
# What the paper fixes: the force-current factor Ki = 156.5774 N/A per bearing
# per axis (L208) and, with Kp = 6 and Kd = 0.0002 (L553), the effective stiffness
# Keff = Kp Gsen GPA Ki - |Kpos| = 17,977 lb/in = 3.148e6 N/m (L554-555, read in
# lb/in as in the model file). Everything else is a design choice, stated here:
#
# Actuator: 8-pole heteropolar radial bearing (pole_angle 22.5 deg) on the
#   stator spindle acting on a laminated target in the rotor bore.
#   - gap 0.508 mm (20 mil). The paper calls a 254 um (10 mil) steady offset
#     "too large" (L726-731): half this gap, the usual catcher-bearing clearance.
#   - pole face 30 mm (axial, the 30 mm stack of the model) x 20 mm = 6 cm^2.
#   - iron path 80 mm per pole-pair loop at mu_r 4000 (silicon-iron laminations):
#     10 um added to each gap.
#   - 140 turns of AWG 18 per pole-pair coil, mean turn 125 mm
#     (2 x (30 + 20) mm around the pole plus the winding build).
#   - bias 3.077 A: the current that gives Ki = 156.58 N/A with this geometry
#     (checked to 0.1 % in tests/magnetics/actuator_test.cc); bias flux 0.52 T,
#     below half of the 1.5 T saturation assumed for the laminations, so the
#     full control range ic = +-i0 is linear. Coil rating 7 A (bias + control).
#   Derived: Ks = 0.861e6 N/m, L = 14.3 mH, R = 0.37 ohm, load capacity 993 N
#   (the rotor weighs 87 N; the 0.8 g step load of the paper is 70 N).
# Amplifier: 0.5418 A/V transconductance, chosen with the sensor gain so that
#   Kp = 6 gives the paper's Keff (6 x 7874 x 0.5418 x 156.57 - Ks = 3.1485e6 N/m);
#   2 kHz current loop (above the 1100 Hz controller cut-off, L556); 150 V supply:
#   the paper's final design peaks at about 120 V with imbalance and runout at
#   20,000 rpm (L751-753) "with adequate margin against clipping" (L790-791),
#   a 150 V bus leaves 20 %; 10 A output limit. Delay 12.5 us: half the period of a
#   40 kHz PWM bridge (the current-loop sampling of a switching amplifier), ahead of
#   the current loop (magnetics/bearing.h).
# Sensors: eddy-current probes of 200 mV/mil = 7874 V/m (the API 670 standard
#   sensitivity), 10 kHz bandwidth, measuring the rotor against the stator
#   (the paper's sensors are on the stator, L196-199), x at 0 deg, y at 90 deg.
# Equivalent PD (open-loop studies): Kp = 6, Kd = 0.0002 s, which gives
#   k = 3.1485e6 N/m and c = Kd Gsen GPA Ki = 133.6 N s/m per axis.
#
#   ambsynth actuator configs/bearings/flywheel137_amb.yaml
actuator:
  turns: 140
  gap: 0.508 mm
  pole_area: 6 cm^2
  pole_angle: 22.5 deg
  bias_current: 3.077 A
  iron_path_length: 80 mm
  iron_relative_permeability: 4000
  saturation_flux_density: 1.5 T
  max_current: 7 A
  max_control_current: 3.077 A
  winding: {wire_gauge: 18, mean_turn_length: 125 mm, temperature: 20 degC, fill_factor: 0.5}
amplifier: {gain: 0.5418 A/V, bandwidth: 2 kHz, max_voltage: 150 V, max_current: 10 A, delay: 12.5 us}
sensor: {gain: 7874 V/m, bandwidth: 10 kHz}
equivalent_pd: {kp: 6, kd: 0.0002 s}
# Catcher (backup) bearing radial clearance: half the magnetic gap, 10 mil, so the
# rotor lands before it touches the poles (the paper's 254 um offset "too large").
catcher_clearance: 0.254 mm
