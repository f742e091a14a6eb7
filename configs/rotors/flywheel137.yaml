# Representative C-Vehicle flywheel of seed paper 002 (S. Lei, A. Palazzolo,
# J. Sound Vib. 314 (2008) 19-38; "Lnnn" = line of the `002` seed text).
#
# REPRESENTATIVE, NOT THE PAPER'S MODEL. The paper gives the topology and a few
# frequencies but no geometry, materials or masses (its Fig. 3 did not survive).
# The topology below is the paper's; the geometry is ours, sized so that the model
# reproduces the published frequencies. Used by studies/flywheel137_openloop.yaml
# and tests/analysis/flywheel137_test.cc.
#
# Topology (paper): 137 nodes, 4 DOF/node, 548 DOF (L72-74, L181-182); bodies in
# this order: stator nodes 1-71 (non-spinning), rotor 72-126 (spinning, inside-out
# composite rim around the stator, L172-173), housing 127-137 (non-spinning);
# lumped mass (L129-130); soft springs 17,513 N/m (100 lbf/in) to ground at stator
# nodes 2 and 70 (L192-193); bearings stator 16 <-> rotor 81 and stator 51 <->
# rotor 113 (L202-203); motor-generator -875,634.5 N/m (-5000 lbf/in) stator 33 <->
# rotor 98 (L205-206). Connected nodes share z: 80 mm (16/81), 230 mm (33/98),
# 380 mm (51/113).
#
# Match (computed by ambsynth; asserted in tests/analysis/flywheel137_test.cc):
#
#   feature                                 paper                     this model
#   --------------------------------------  ------------------------  ---------------
#   rigid check at 20,000 rpm (stator       rigid-body model 67, 124,  66.99, 123.98,
#   fixed, E and G x 1000), first 4 modes   125, 274 Hz; their FE 70,  124.98, 273.97 Hz
#   (bw conical, fw cyl, bw cyl, fw conical) 128, 129, 274 (L209-212)  (each within 0.05 Hz)
#   same, at 0 rpm                          -                         121.11 (x2), 139.24 (x2)
#   highest rigid-body mode, 0 rpm, conical 148.6 Hz = 933.9 rad/s    148.60 Hz (933.69 rad/s)
#                                           (L353-354)                (within 0.05 Hz)
#   first bending mode, speed invariant     549.16 Hz = 3450.5 rad/s  549.26 Hz at 0 and at
#                                           (L354-355, L385-386)      20,000 rpm (within 0.2 Hz)
#   conical mode rises with speed           yes (L385-390)            forward 148.6 -> 274.2 Hz
#                                                                     at 20,000 rpm; backward falls
#   1X crossing of the conical mode         "well below 4000 rpm"     355 rpm (assembly conical,
#                                           (L380-384)                forward); see (3) below
#   1X crossing of higher modes             above 25,000 rpm (L384)   bending: 32,956 rpm
#   rotor Ip/It                             < 1 (L611-612)            0.62
#
# Interpretation (the paper does not state the speed or stiffness of its checks):
#  (1) The rigid check's four modes are read at the operating speed 20,000 rpm:
#      with isotropic bearings a rigid rotor has only two distinct frequencies at
#      0 rpm (here 121.11 and 139.24 Hz, each double), so four distinct values
#      need either speed or strong anisotropy; AMBs are isotropic. At 20,000 rpm,
#      67/274 Hz are the backward/forward conical modes (274 - 67 = (Ip/It) x
#      333.3 Hz gives Ip/It = 0.62 < 1, as L611-612 says) and 124/125 Hz the
#      cylindrical pair, split by 1 Hz through the cylindrical-conical coupling:
#      the rotor's mass centre sits 17 mm from the bearing midpoint, towards
#      brg_right.
#  (2) "Open loop" = bearings as equivalent springs/dampers (L88-90), stator on
#      its soft end-plate springs. The 148.6 Hz highest rigid-body mode is the
#      rotor tilting against the stator at 0 rpm (it involves both, as in Fig. 4);
#      with the stator free it sits above the grounded-stator value (139.24 Hz),
#      and the stator's tilt inertia sets how far. The 549 Hz first bending mode is
#      the stator's (99.96 % of its motion), hence speed invariant.
#  (3) A conical mode at or above 148.6 Hz that rises with speed can only meet 1X
#      above 8918 rpm, so the paper's "well below 4000 rpm" crossing (L380-384)
#      must be of another conical mode. Here it is the whole rotor+stator assembly
#      tilting on the 100 lbf/in end-plate springs: 5.68 Hz at 0 rpm, forward
#      branch 23.4 Hz at 20,000 rpm, 1X crossing at 355 rpm. This model also has
#      1X crossings of the rotor-stator modes at 6999 (backward conical), 8004 and
#      8175 (cylindrical) and 13,568 rpm (forward conical). The paper's "critical
#      speed below 5000 rev/min for the complete speed interval" (L377-378) cannot
#      hold for them: rotor-stator modes at 131-149 Hz that fall slowly or rise with
#      speed must meet 1X at 6999 rpm or above. It is read as a statement about the
#      mode drawn in its Fig. 6 only.
#
# Assumptions:
#  - Bearings: k = 17,977 lbf/in = 3.148e6 N/m per bearing per axis, the paper's
#    Keff at Kp = 6 (L554-555) read in lb/in. Its N/m figure, 148,256 N/m, cannot be
#    right: two such bearings (296,512 N/m) could not hold the rotor against the
#    motor's -875,634.5 N/m. With this k and the rigid-check frequencies the rotor
#    mass follows: m = (2k - 875,634.5 N/m) / (2 pi 124.5 Hz)^2 = 8.9 kg.
#    The bearings are ../bearings/flywheel137_amb.yaml: Ki = 156.58 N/A (the paper's),
#    Ks = 0.859e6 N/m from the chosen geometry, amplifier and sensor gains chosen so
#    that Kp = 6 gives this Keff (3.1484e6 N/m), hence c = (Kd/Kp)(Keff + Ks) =
#    133.6 N s/m with Kd = 0.0002 (L553). The paper does not say which stiffness its
#    rigid check used; here it is the same bearings.
#  - Rotor: a carbon/epoxy tube, OD 250.4 mm, ID 214.9 mm, 427.2 mm long, 8.87 kg,
#    Ip 0.121 kg m^2, It 0.195 kg m^2 about its mass centre, rim speed 262 m/s and
#    about 265 kJ at 20,000 rpm. The bearing targets and motor magnets on its bore
#    are lumped into this one equivalent material (E 60 GPa axial, G 5 GPa, 1600
#    kg/m^3). E and G do not touch the published frequencies (rigid-body and stator
#    modes), but they set the rotor's own bending modes, 2.7-3.2 kHz in the closed
#    loop (shear-dominated on this short, thick tube: G decides them), and those are
#    the modes the controller's high-frequency gain reaches (studies/
#    flywheel_baseline.yaml). The paper gives no rotor data to check them against:
#    G = 5 GPa is a representative in-plane shear modulus of a carbon/epoxy rim.
#  - Stator: a steel spindle, OD 78.9 mm, ID 48.9 mm, 490 mm long, carrying rigid
#    steel annuli (disks): the AMB stator stacks at nodes 16 and 51 (OD 212 mm,
#    30 mm wide, 7.2 kg each), the motor-generator stator at node 33 (60 mm, 14.3 kg)
#    and the end plates at nodes 2 and 70 (OD 300 mm, 10.5 mm, 5.4 kg each). The
#    spindle diameter sets the 549 Hz bending mode, the end plates the 148.6 Hz
#    conical mode. Stator 51.1 kg.
#  - Housing (vacuum vessel): a steel tube, OD 420 mm, 6 mm wall, 490 mm long, 30.0
#    kg, mounted to ground at both ends (nodes 127, 137) by 1e9 N/m springs (a bolted
#    flange on a stiff frame). It is not connected to the stator or the rotor: the
#    paper's stator goes to ground through the 100 lbf/in springs (L192-193) and the
#    "vacuum vessel and plates" are "modeled as springs to ground" (L503-504). Its
#    modes (1125 Hz bounce, 1384 Hz rocking on the mounts) lie above the 549 Hz
#    first bending mode, so no mode falls between the 148.6 Hz and 549 Hz modes at
#    0 rpm (L371-377), and above 274 Hz in the rigid check.
#  - Damping (not given by the paper, whose model has "damping-gyroscopic
#    matrices", L583-586): the non-spinning stator and housing carry
#    stiffness-proportional structural damping of 0.5 % at their first bending
#    mode (549 Hz) and first mode (1125 Hz); the end-plate mounts 50 N s/m each
#    (about 2 % on the 5.7 Hz assembly tilt). Without them those modes are
#    undamped, and the closed loop's slight phase lag at low frequency (the
#    integrator) and the tracking notches sweeping through them turn them
#    marginally unstable (studies/flywheel_baseline.yaml).
#  - Rotor material damping (rotating, with its circulatory term; rotor/rotor_model.h):
#    loss factor 0.01 taken as stiffness-proportional viscous damping at 2.9 kHz, the
#    rotor's own first bending (damping ratio 0.5 % there, rising with frequency,
#    none on rigid-body motion). Carbon/epoxy laminates have loss factors of about
#    0.2-2 % (fibre- to matrix-dominated); the bonded bearing targets and magnet
#    segments of the rim add joint damping: 1 % is a middle value, not a measured one.
#    It decides the rotor's bending modes at 2.7-3.2 kHz and above, which the
#    controller's high-frequency gain reaches; above the first critical speed of a
#    mode the same damping drives its forward whirl towards instability (the
#    circulatory term), which the closed-loop verdict includes.
#  - Total mass 90 kg. The mesh (5-10 mm elements on 79-420 mm tubes) is set by the
#    paper's node numbers; ambsynth warns about short elements, which is expected.
name: flywheel137
materials:
  - {name: steel, E: 200 GPa, nu: 0.3, density: 7850 kg/m^3}
  - {name: cfrp, E: 60 GPa, G: 5 GPa, density: 1600 kg/m^3}
bodies:
  # Nodes 1-71. Node 2 and 70: end plates; 16, 51: AMB stators; 33: motor-generator.
  - name: stator
    spinning: false
    mass: lumped
    damping: {ratio: 0.5 %, at: 549 Hz}  # structural damping (assumption, see header)
    z0: 0 m
    sections:
      - {length: 10 mm, outer_diameter: 78.9 mm, inner_diameter: 48.9 mm, material: steel, elements: 1}    # nodes 1-2
      - {length: 70 mm, outer_diameter: 78.9 mm, inner_diameter: 48.9 mm, material: steel, elements: 14}   # 2-16
      - {length: 150 mm, outer_diameter: 78.9 mm, inner_diameter: 48.9 mm, material: steel, elements: 17}  # 16-33
      - {length: 150 mm, outer_diameter: 78.9 mm, inner_diameter: 48.9 mm, material: steel, elements: 18}  # 33-51
      - {length: 100 mm, outer_diameter: 78.9 mm, inner_diameter: 48.9 mm, material: steel, elements: 19}  # 51-70
      - {length: 10 mm, outer_diameter: 78.9 mm, inner_diameter: 48.9 mm, material: steel, elements: 1}    # 70-71
  # Nodes 72-126 (z 33.5-460.7 mm). Node 81, 113: bearing targets; 98: motor rotor.
  - name: rotor
    spinning: true
    mass: lumped
    damping: {loss_factor: 0.01, at: 2.9 kHz}  # rotating material damping (see header)
    z0: 33.5 mm
    sections:
      - {length: 46.5 mm, outer_diameter: 250.4 mm, inner_diameter: 214.9 mm, material: cfrp, elements: 9}   # 72-81
      - {length: 150 mm, outer_diameter: 250.4 mm, inner_diameter: 214.9 mm, material: cfrp, elements: 17}   # 81-98
      - {length: 150 mm, outer_diameter: 250.4 mm, inner_diameter: 214.9 mm, material: cfrp, elements: 15}   # 98-113
      - {length: 80.7 mm, outer_diameter: 250.4 mm, inner_diameter: 214.9 mm, material: cfrp, elements: 13}  # 113-126
  # Nodes 127-137 (z 0-490 mm, 49 mm apart).
  - name: housing
    spinning: false
    mass: lumped
    damping: {ratio: 0.5 %, at: 1125 Hz}  # structural damping (assumption, see header)
    z0: 0 m
    sections:
      - {length: 490 mm, outer_diameter: 420 mm, inner_diameter: 408 mm, material: steel, elements: 10}
disks:
  - {node: 2, material: steel, outer_diameter: 300 mm, inner_diameter: 78.9 mm, width: 10.5 mm}   # end plate
  - {node: 70, material: steel, outer_diameter: 300 mm, inner_diameter: 78.9 mm, width: 10.5 mm}  # end plate
  - {node: 16, material: steel, outer_diameter: 212 mm, inner_diameter: 78.9 mm, width: 30 mm}    # AMB stator
  - {node: 51, material: steel, outer_diameter: 212 mm, inner_diameter: 78.9 mm, width: 30 mm}    # AMB stator
  - {node: 33, material: steel, outer_diameter: 212 mm, inner_diameter: 78.9 mm, width: 60 mm}    # motor-generator stator
springs:
  - {name: endplate_left, node: 2, to: ground, k: 100 lbf/in, c: 50 N*s/m}
  - {name: endplate_right, node: 70, to: ground, k: 100 lbf/in, c: 50 N*s/m}
  - {name: motor_generator, node: 33, to: 98, k: -5000 lbf/in}
  - {name: housing_mount_left, node: 127, to: ground, k: 1e9 N/m}
  - {name: housing_mount_right, node: 137, to: ground, k: 1e9 N/m}
# The magnetic bearings (actuator, amplifier, sensors: ../bearings/flywheel137_amb.yaml).
# With their equivalent PD law (Kp = 6, Kd = 0.0002 s) each also acts as a spring of
# its name, k = 3.1484e6 N/m and c = 133.6 N s/m per axis, rotor against stator.
bearings:
  - {name: brg_left, rotor_node: 81, stator_node: 16, include: ../bearings/flywheel137_amb.yaml}
  - {name: brg_right, rotor_node: 113, stator_node: 51, include: ../bearings/flywheel137_amb.yaml}
