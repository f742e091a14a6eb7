# overhung001_3disk: the `001` seed's 3-disk lumped model of the overhung flexible rotor (Tables 1, 2).
# Source: conference paper on nonlinear control of an overhung flexible rotor on AMBs,
# the `001` seed text; "Lnnn" = line in that file. Used by
# studies/overhung001_3disk_openloop.yaml; checked by tests/analysis/seed_models_test.cc.
#
# THE PAPER'S MODEL (L116-320, L656-718): rigid "disks" at 3 nodes, joined by massless Euler-Bernoulli beams
# (the 4x4 stiffness of eq. 7 in both planes); lumped M = diag(m_i, J_ti); gyroscopic J_pi * Omega;
# translational damping alpha at the nodes, none on the tilts. Node 1 is the overhung disk, nodes 2 and 3 the
# left and right bearing journals. The feedback-linearising control holds the journals at zero displacement
# (eq. 20; "the points corresponding to the bearings remain at zero displacement", L711-712), which leaves
# "4 degrees of freedom per plane" (L703). So the journals are PINNED here: translation fixed, tilt free.
#
# AMBSYNTH NODES: paper node 1 -> node 1 (z = 0), paper node 2 -> node 5 (z = 334 mm), paper node 3 ->
# node 7 (z = 502 mm). Nodes 2-4 and 6 are massless points inside the massless spans. They change no
# frequency, since a cubic Euler-Bernoulli element is exact under nodal loads, so subdividing a massless span
# changes nothing. They give the mode shapes along the shaft (the paper drew the same cubic between nodes,
# L708-710). They are also needed: Campbell tracking uses the MAC of the translational DOFs only. With only
# the 3 paper nodes, node 1 would be the only free translation, every forward mode would have MAC = 1
# with every other, the tracked ids would scramble, and well over 100 spurious "critical speeds" would be
# reported.
#
# TAKEN FROM THE PAPER (quoted): Table 1 (L656-666): m1, m2, m3 = .228, .192, .130 kg; J_t1, J_t2 =
#   .000638, .000657 kg m^2; alpha = 1.5 N s/m.
# ASSUMED OR INFERRED (Table 1's shaft E, I and lengths and every J_p are lost from the OCR or never given):
#   - J_t3 = 7.9e-5 kg m^2 (OCR: "7.9 x 10^-9"). 7.9e-5 equals the 5-disk J_t5 + half a span element,
#     4.2e-5 + 0.0155 * 0.084^2 / 3 = 7.85e-5. With 7.9e-9, FW3 would move from 21136 to 21445 rpm (+1.8 %).
#   - shaft from the 5-disk Table 3 (L812-845): I = 1.4e-9 m^4, overhang 0.334 m = L1 + L2 and bearing
#     span 0.168 m = L3 + L4. This agrees with the lumping rule: J_t2(5-disk) = m2 (L1+L2)^2 / 12.
#   - E = 70 GPa, aluminium. Table 3 prints "30x10^9 Pa", but the text says "We deliberately specified an
#     aluminum modulus (see Table 1)" (L725-726). 70 GPa reproduces the paper's own static-deflection initial
#     state (L735-746, rotor resting with 0.3 mm gaps): R1Y = -3.91 mm against the quoted -3.9 mm (30 GPa:
#     -4.48 mm), slopes .01003/.00876/.00812 against .00994/.00869/.00823. With 30 GPa the critical speeds
#     are about 35 % below Table 2 (FW1 931 rpm).
#   - outer_diameter 12.995396 mm only sets I = pi d^4/64 = 1.4e-9 m^4. The shaft is massless as in the
#     paper (density 1e-6 kg/m^3: about 1e-10 of the rotor mass). shear_coefficient 1e12 makes it
#     Euler-Bernoulli. nu does not matter.
#   - J_p (no value in the paper): solid cylinders, m r^2 / 2. The radii come from the unbalance radii,
#     which are "1% of disk radii" (L750-751): a1x = .381 mm gives a disk radius of 38.1 mm, a2x/a3x =
#     .127 mm give a journal radius of 12.7 mm; shaft radius d/2 for the shaft mass lumped into each node.
#     The mass split is the one the 5-disk Table 3 implies (see overhung001_5disk.yaml):
#       node 1: 0.197 kg disk at 38.1 mm + 0.031 kg shaft = 1.4364e-4 kg m^2
#       node 2: 0.1455 kg journal at 12.7 mm + 0.0465 kg shaft = 1.2715e-5 kg m^2
#       node 3: 0.1145 kg journal at 12.7 mm + 0.0155 kg shaft = 9.561e-6 kg m^2
#     These are NOT fitted. Fitted values (1.2e-4 / 1.2e-5 / 1.2e-5, fitted to Tables 2 and 4 by hand) bring every
#     Table 2 speed within 0.6 %, but a comparison against the table they were fitted to proves nothing.
#   - alpha only at node 1: the journals are pinned, so their damping has no effect.
#
# COMPARISON WITH TABLE 2 (L668-680), synchronous (1X) critical speeds, rpm. The paper's rpm values are used.
# They agree with its rad/s values except FW(1): "148 rad/sec (1429 rpm)", and 1429 rpm = 149.6 rad/s.
# "This model" = studies/overhung001_3disk_openloop.yaml (golden values, asserted at rtol 1e-6 by
# SeedOverhung001.ThreeDiskGolden):
#   mode    Table 2    this model            difference
#   FW(1)     1429      1422.11 (148.9 rad/s)   -0.48 %
#   BW(1)     1416      1408.14 (147.5 rad/s)   -0.56 %
#   FW(2)    13254     13474.99 (1411.1 rad/s)  +1.67 %
#   BW(2)    11220     11062.03 (1158.4 rad/s)  -1.41 %
#   FW(3)    21075     21136.39 (2213.4 rad/s)  +0.29 %
#   BW(3)    20302     20201.10 (2115.5 rad/s)  -0.50 %
# All within 2 % (asserted). Likely reason for the rest: J_p is unknown. Our geometric J_p of the overhung
# disk splits FW(2)/BW(2) more widely than the paper does (+1.7 % / -1.4 %). The structure (K, M, G) is the
# paper's: the test rebuilds it from eq. 7 and Table 1 on its own and matches it to 1e-6. The 4th pair
# ("substantially greater", L713-718, not tabulated) crosses 1X at 49972 rpm (BW) and 56208 rpm (FW),
# outside the study's 0-30000 rpm.
# At rest (modal, 0 rpm; each a forward/backward pair): 148.188, 1266.278, 2156.376, 5529.589 rad/s.
name: overhung001_3disk
materials:
  # Aluminium modulus (see header); massless, Euler-Bernoulli shaft.
  - {name: shaft, E: 70 GPa, nu: 0.33, density: 1e-6 kg/m^3}
bodies:
  - name: rotor
    spinning: true
    mass: lumped
    sections:
      # Overhang: paper node 1 (disk) to node 2 (left journal).
      - {length: 334 mm, outer_diameter: 12.995396 mm, material: shaft, elements: 4,
         shear_coefficient: 1e12}
      # Bearing span: paper node 2 to node 3 (right journal).
      - {length: 168 mm, outer_diameter: 12.995396 mm, material: shaft, elements: 2,
         shear_coefficient: 1e12}
disks:
  # Table 1 masses and J_t (J_t3 corrected, see header); J_p assumed (see header).
  - {node: 1, mass: 0.228 kg, Id: 0.000638 kg*m^2, Ip: 1.4364e-4 kg*m^2}   # paper node 1, overhung disk
  - {node: 5, mass: 0.192 kg, Id: 0.000657 kg*m^2, Ip: 1.2715e-5 kg*m^2}   # paper node 2, left journal
  - {node: 7, mass: 0.130 kg, Id: 7.9e-5 kg*m^2, Ip: 9.561e-6 kg*m^2}      # paper node 3, right journal
springs:
  # Table 1 translational damping alpha (eq. 9/10: [C0] = diag(alpha, 0, ...)); no stiffness.
  - {name: alpha1, node: 1, to: ground, c: 1.5 N*s/m}
constraints:
  # Journals held at zero displacement by the I/O-linearising control (eq. 20): pinned.
  - {node: 5, type: pinned}
  - {node: 7, type: pinned}
