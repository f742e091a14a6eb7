# The `000` see-saw beam (seesaw000.yaml) with structural damping, for closed-loop studies: 0.5 %
# of critical at 100 Hz, stiffness-proportional (Rayleigh beta = 2 zeta / omega; 3.5 % at the
# 708 Hz mode). The thesis gives no damping for its beam; this value is an assumption, typical of
# a bolted steel bar. The body is restated because an included list is replaced, not merged: its
# section is seesaw000.yaml's (keep the two in step).
include: seesaw000.yaml
bodies:
  - name: beam
    spinning: false
    damping: {ratio: 0.005, at: 100 Hz}
    sections:
      - {length: 0.5 m, outer_diameter: 6.543621 mm, material: steel, elements: 80,
         added_mass_per_length: 0.665049 kg/m, shear_coefficient: 3.031845}
