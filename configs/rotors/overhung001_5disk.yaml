# overhung001_5disk: the `001` seed's 5-disk lumped model of the overhung flexible rotor (Tables 3, 4).
# Source: the `001` seed text; "Lnnn" = line in that file. Used by
# studies/overhung001_5disk_openloop.yaml; checked by tests/analysis/seed_models_test.cc. The modelling is
# the one described in overhung001_3disk.yaml (massless Euler-Bernoulli spans, lumped diagonal M,
# gyroscopics, alpha damping, pinned journals). This file only lists what differs.
#
# THE PAPER'S MODEL: 5 nodes. Shaft mass and inertia are lumped "at the midpoints of the respective shaft
# spans" (L764-766). The journals are paper nodes 3 and 5 ("bearing journals at numbers three and five",
# L766-767). Their translations are decoupled by the control (L786), which makes them pinned.
#
# AMBSYNTH NODES: paper nodes 1, 2, 3, 4, 5 -> nodes 1, 3, 5, 6, 7 (z = 0, 167, 334, 418, 502 mm). Nodes 2
# and 4 are massless points inside the massless spans (they change no frequency; they are needed for
# Campbell tracking, see overhung001_3disk.yaml). The z positions are those of overhung001_3disk.yaml.
#
# TAKEN FROM THE PAPER (quoted): Table 3 (L812-845): L1..L4 = .167, .167, .084, .084 m; I = 1.4e-9 m^4;
#   m2 = .062 kg, m5 = .1145 kg; J_t1, J_t2, J_t3, J_t5 = .000349, .000578, .00033, .000042 kg m^2;
#   alpha = 1.5 N s/m.
# ASSUMED OR INFERRED (m1, m3, m4, J_t4 and every J_p are lost or never given):
#   - E = 70 GPa, not the OCR'd "30x10^9" (reasons in overhung001_3disk.yaml; the static initial state of the
#     5-disk model, L903-906, also fits 70 GPa better: R1Y -3.89 mm against the quoted -4.0 mm; 30 GPa gives
#     -4.44 mm). With 30 GPa the critical speeds are about 35 % below Table 4.
#   - m1, m3, m4 come from the 3-disk Table 1 and the lumping rules (3-disk: shaft halves to the adjacent
#     nodes; 5-disk: whole span at the span midpoint):
#       span shaft mass 2 (m3(3-disk) - m5) = 2 (.130 - .1145) = .031 kg. That is .185 kg/m, the same as the
#       overhang's .062/.334 = .186 kg/m;
#       m1 = .228 - .062/2 = .197 kg;  m3 = .192 - .062/2 - .031/2 = .1455 kg;  m4 = .031 kg;
#     cross-checks: J_t1(3) - J_t1(5) = 2.89e-4, and (.031)(.167^2)/3 = 2.88e-4;
#                   J_t2(3) = .00033 + 2.88e-4 + .0155(.084^2)/3 = 6.55e-4, quoted .000657.
#   - J_t4 = m4 (L3+L4)^2 / 12 = .031 (.168^2) / 12 = 7.291e-5 kg m^2 (the rule that gives J_t2, see above).
#   - J_p = m r^2 / 2: disk 38.1 mm, journals 12.7 mm (from the "1% of disk radii" unbalance radii, L750-751),
#     shaft 6.4977 mm. Not fitted (see overhung001_3disk.yaml).
#   - alpha at the free nodes 1, 2, 4 (paper numbering); the journals are pinned.
#
# COMPARISON WITH TABLE 4 (L847-883), synchronous (1X) critical speeds, rpm (the paper's rpm and rad/s
# agree). "This model" = studies/overhung001_5disk_openloop.yaml (golden values, asserted at rtol 1e-6 by
# SeedOverhung001.FiveDiskGolden):
#   mode    Table 4    this model              difference
#   FW(1)     1490      1489.99 (156.0 rad/s)     -0.00 %
#   BW(1)     1471      1474.36 (154.4 rad/s)     +0.23 %
#   FW(2)    13598     13848.07 (1450.2 rad/s)    +1.84 %
#   BW(2)    11488     11328.61 (1186.3 rad/s)    -1.39 %
#   FW(3)    22078     22212.97 (2326.1 rad/s)    +0.61 %
#   BW(3)    21123     21048.67 (2204.2 rad/s)    -0.35 %
#   FW(4)    35237     35803.32 (3749.3 rad/s)    +1.61 %
#   BW(4)    32754     32559.35 (3409.6 rad/s)    -0.59 %
#   FW(5)    40298     40884.57 (4281.4 rad/s)    +1.46 %
#   BW(5)    36478     36242.56 (3795.3 rad/s)    -0.65 %
# All within 2 % (asserted). The likely reason is the same as for the 3-disk model: the geometric J_p
# splits forward and backward more widely than the paper does (forward high, backward low). The fitted
# J_p (fitted to the tables by hand: 1.2e-4 disk, 1.2e-5 journals, 0 shaft) would give within 1.3 %.
# At rest (modal, 0 rpm; forward/backward pairs): 155.209, 1302.643, 2255.050, 3563.311, 3905.105,
# 6235.029, 11576.03 rad/s.
name: overhung001_5disk
materials:
  # Aluminium modulus (see header); massless, Euler-Bernoulli shaft.
  - {name: shaft, E: 70 GPa, nu: 0.33, density: 1e-6 kg/m^3}
bodies:
  - name: rotor
    spinning: true
    mass: lumped
    sections:
      - {length: 167 mm, outer_diameter: 12.995396 mm, material: shaft, elements: 2,
         shear_coefficient: 1e12}   # L1: paper node 1 -> 2
      - {length: 167 mm, outer_diameter: 12.995396 mm, material: shaft, elements: 2,
         shear_coefficient: 1e12}   # L2: paper node 2 -> 3 (left journal)
      - {length: 84 mm, outer_diameter: 12.995396 mm, material: shaft, elements: 1,
         shear_coefficient: 1e12}   # L3: paper node 3 -> 4
      - {length: 84 mm, outer_diameter: 12.995396 mm, material: shaft, elements: 1,
         shear_coefficient: 1e12}   # L4: paper node 4 -> 5 (right journal)
disks:
  - {node: 1, mass: 0.197 kg, Id: 0.000349 kg*m^2, Ip: 1.4298e-4 kg*m^2}   # paper 1: disk (m1 inferred)
  - {node: 3, mass: 0.062 kg, Id: 0.000578 kg*m^2, Ip: 1.309e-6 kg*m^2}    # paper 2: overhang shaft
  - {node: 5, mass: 0.1455 kg, Id: 0.00033 kg*m^2, Ip: 1.1734e-5 kg*m^2}   # paper 3: left journal (m3 infer.)
  - {node: 6, mass: 0.031 kg, Id: 7.291e-5 kg*m^2, Ip: 6.54e-7 kg*m^2}     # paper 4: span shaft (inferred)
  - {node: 7, mass: 0.1145 kg, Id: 0.000042 kg*m^2, Ip: 9.234e-6 kg*m^2}   # paper 5: right journal
springs:
  # Table 3 translational damping alpha at the free nodes; no stiffness.
  - {name: alpha1, node: 1, to: ground, c: 1.5 N*s/m}
  - {name: alpha2, node: 3, to: ground, c: 1.5 N*s/m}
  - {name: alpha4, node: 6, to: ground, c: 1.5 N*s/m}
constraints:
  # Journals (paper nodes 3 and 5) held at zero displacement by the control: pinned.
  - {node: 5, type: pinned}
  - {node: 7, type: pinned}
