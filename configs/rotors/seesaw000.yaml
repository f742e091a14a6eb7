# seesaw000: the `000` seed's pinned "see-saw" steel beam as a non-spinning ambsynth body.
# Source: Jayanth, M.S. thesis (NCSU), the `000` seed text; "Lnnn" = line in that
# file. Used by studies/seesaw000_openloop.yaml; checked by tests/analysis/seed_models_test.cc.
#
# TAKEN FROM THE THESIS (quoted)
#   - steel, density 7700 kg/m^3, Young's modulus 210 GPa (L208-210);
#   - "overall dimensions were 0.5 m by 0.04 m by 0.003 m" (L210-212);
#   - FE model of "three-dimensional beam elements created from 81 nodes" (L206-208), exported with 2 DOF
#     per node, vertical y and the rotation in the XY (vertical) plane (L306-316);
#   - "pinned about its center of mass to allow a 'seesaw' pitching motion" (L129); the rigid pitch mode
#     is kept in the model at 0 Hz (L195, L266); undamped (L274).
# ASSUMED (the text does not say)
#   - the 3 mm side is vertical, i.e. bending thickness h = 3 mm, width b = 40 mm (see ALTERNATIVES);
#   - a plain prismatic bar: no slots (L197), no hardware. It weighs 0.462 kg, about HALF the quoted
#     "total rotor mass was 0.9394 kg" (L211-212);
#   - 81 equally spaced nodes (80 elements of 6.25 mm); the pin at the centre node 41 (z = 0.25 m):
#     y fixed, pitch rotation free. Actuator/sensor nodes 13 and 69 (L1967-1969) carry no mass;
#   - Poisson's ratio 0.3 (not given; it only enters the small shear correction).
# SECTION: ambsynth sections are circular, and no circle has the flat bar's small I/A (a solid circle
#   has I/A = d^2/16, a tube more), so EI and mass per length cannot both come from one diameter:
#   - outer_diameter 6.543621 mm: a solid circle with the bar's I = b h^3/12 = 9.0e-11 m^4 (EI = 18.9 N m^2);
#     its rotary inertia rho*I is then also the bar's;
#   - added_mass_per_length 0.665049 kg/m = rho (b h - pi d^2/4): mass per length is the bar's rho b h =
#     0.924 kg/m (ambsynth lumps added mass at the nodes; with 80 elements this costs < 0.1 %, see below);
#   - shear_coefficient 3.031845 = kappa_rect * (b h)/(pi d^2/4), kappa_rect = 10(1+nu)/(12+11nu) =
#     0.849673 (Cowper, rectangle), so kappa*G*A is the bar's.
#   Only the vertical (y-z) plane is modelled, as in the thesis's 2-DOF-per-node model: x and its slope b
#   are fixed at every node (otherwise the circular section would duplicate every mode in a lateral
#   plane that, for the real bar, is (40/3)^2 = 178 times stiffer).
#
# COMPARISON WITH THE THESIS (Hz). Table 2.1 = ANSYS (L219-258), Table 2.2 = MATLAB eig of the exported
# M, K (L416-477). The thesis has no measured frequencies. "This model" = studies/seesaw000_openloop.yaml
# (golden values, asserted at rtol 1e-6 by SeedSeesaw000.GoldenFrequencies).
#   mode       Table 2.1  Table 2.2   this model   vs Table 2.1   shape in this model
#   1 rigid       0          0          0              -          pitch about node 41
#   2            78.9       78.7       40.4806       -48.7 %      1st symmetric  (each half clamped-free)
#   3           171.4      171.1      177.3988        +3.5 %      1st antisymmetric (each half pinned-free)
#   4           479.0      479.0      253.3872       -47.1 %      2nd symmetric
#   5           622.7      622.6      574.1346        -7.8 %      2nd antisymmetric
#   6             -          -        708.3943          -         3rd symmetric (the thesis designed for
#                                                                 four flexible modes below 1000 Hz, L163)
# The model does NOT reproduce the thesis: modes 2 and 4 are about half the thesis values; modes 3 and 5
# are within 3.5 % and 7.8 %. The model itself is what the text describes: it agrees with the continuum
# Euler-Bernoulli beam (each half clamped-free / pinned-free, beta*l = 1.8751, 3.9266, 4.6941, 7.0686,
# 7.8548 -> 40.49, 177.57, 253.77, 575.44, 710.56 Hz) to 0.03-0.3 % (shear, rotary inertia, the mesh;
# 160 elements move the values by <= 0.09 %).
# Likely reason: the quoted dimensions are not the FE geometry. The quoted mass is twice the bar's, and
# the geometry drawing (Fig. 2.2, lost in the OCR) and the slots are unknown. The pattern of the
# mismatch points at the centre: the symmetric modes have zero slope at the pin, so each half is a
# cantilever that is most sensitive to the stiffness near its root; the antisymmetric modes have zero
# moment there and are insensitive to it. A stiff central hinge block would raise modes 2 and 4 and
# hardly move 3 and 5. Exploratory only, a 2-parameter fit to 4 numbers that the text does not support:
# a rigid central block 141.6 mm long (same mass per length) plus 6e-4 kg m^2 of pitch inertia at the
# pin gives 78.8 / 173.5 / 492.8 / 623.8 Hz.
# ALTERNATIVES checked (same pin; frequencies of a uniform bar scale with the bending thickness, so the
# first two are this model's values scaled). None reproduces Table 2.1:
#   - 40 mm side vertical: x 40/3, i.e. 540, 2365, ... Hz: one flexible mode below 1000 Hz;
#   - a thickness that gives the quoted mass (h = 6.1 mm): x 6.1/3, i.e. 82.3, 360.7, 515.2, 1167 Hz;
#   - no pin (free-free 0.5 m bar, 3 mm, analytic): 64.4, 177.6, 348.1, 575.4 Hz.
# Related thesis values, not compared: Table 5.1 (plant with actuator dynamics, L1992-2035) 0, 42.1
# (actuator electrical), 82.9, 174.4, 484.3, 624.8 Hz.
name: seesaw000
materials:
  - {name: steel, E: 210 GPa, nu: 0.3, density: 7700 kg/m^3}
bodies:
  - name: beam
    spinning: false
    sections:
      - {length: 0.5 m, outer_diameter: 6.543621 mm, material: steel, elements: 80,
         added_mass_per_length: 0.665049 kg/m, shear_coefficient: 3.031845}
constraints: [
  # The pin at the centre node 41: vertical translation fixed, pitch rotation (a) free.
  {node: 41, dofs: [y]},
  # Planar model (the thesis's y, alpha per node): out-of-plane translation x and its slope b fixed.
  {node: 1, dofs: [x, b]}, {node: 2, dofs: [x, b]}, {node: 3, dofs: [x, b]}, {node: 4, dofs: [x, b]},
  {node: 5, dofs: [x, b]}, {node: 6, dofs: [x, b]}, {node: 7, dofs: [x, b]}, {node: 8, dofs: [x, b]},
  {node: 9, dofs: [x, b]}, {node: 10, dofs: [x, b]}, {node: 11, dofs: [x, b]}, {node: 12, dofs: [x, b]},
  {node: 13, dofs: [x, b]}, {node: 14, dofs: [x, b]}, {node: 15, dofs: [x, b]}, {node: 16, dofs: [x, b]},
  {node: 17, dofs: [x, b]}, {node: 18, dofs: [x, b]}, {node: 19, dofs: [x, b]}, {node: 20, dofs: [x, b]},
  {node: 21, dofs: [x, b]}, {node: 22, dofs: [x, b]}, {node: 23, dofs: [x, b]}, {node: 24, dofs: [x, b]},
  {node: 25, dofs: [x, b]}, {node: 26, dofs: [x, b]}, {node: 27, dofs: [x, b]}, {node: 28, dofs: [x, b]},
  {node: 29, dofs: [x, b]}, {node: 30, dofs: [x, b]}, {node: 31, dofs: [x, b]}, {node: 32, dofs: [x, b]},
  {node: 33, dofs: [x, b]}, {node: 34, dofs: [x, b]}, {node: 35, dofs: [x, b]}, {node: 36, dofs: [x, b]},
  {node: 37, dofs: [x, b]}, {node: 38, dofs: [x, b]}, {node: 39, dofs: [x, b]}, {node: 40, dofs: [x, b]},
  {node: 41, dofs: [x, b]}, {node: 42, dofs: [x, b]}, {node: 43, dofs: [x, b]}, {node: 44, dofs: [x, b]},
  {node: 45, dofs: [x, b]}, {node: 46, dofs: [x, b]}, {node: 47, dofs: [x, b]}, {node: 48, dofs: [x, b]},
  {node: 49, dofs: [x, b]}, {node: 50, dofs: [x, b]}, {node: 51, dofs: [x, b]}, {node: 52, dofs: [x, b]},
  {node: 53, dofs: [x, b]}, {node: 54, dofs: [x, b]}, {node: 55, dofs: [x, b]}, {node: 56, dofs: [x, b]},
  {node: 57, dofs: [x, b]}, {node: 58, dofs: [x, b]}, {node: 59, dofs: [x, b]}, {node: 60, dofs: [x, b]},
  {node: 61, dofs: [x, b]}, {node: 62, dofs: [x, b]}, {node: 63, dofs: [x, b]}, {node: 64, dofs: [x, b]},
  {node: 65, dofs: [x, b]}, {node: 66, dofs: [x, b]}, {node: 67, dofs: [x, b]}, {node: 68, dofs: [x, b]},
  {node: 69, dofs: [x, b]}, {node: 70, dofs: [x, b]}, {node: 71, dofs: [x, b]}, {node: 72, dofs: [x, b]},
  {node: 73, dofs: [x, b]}, {node: 74, dofs: [x, b]}, {node: 75, dofs: [x, b]}, {node: 76, dofs: [x, b]},
  {node: 77, dofs: [x, b]}, {node: 78, dofs: [x, b]}, {node: 79, dofs: [x, b]}, {node: 80, dofs: [x, b]},
  {node: 81, dofs: [x, b]}
]
