# Free-free steel beam, 1 m long, 10 mm diameter, 40 elements (41 nodes).
name: ffbeam
materials:
  - include: ../materials/steel.yaml
bodies:
  - name: shaft
    spinning: true
    sections:
      - {length: 1 m, outer_diameter: 10 mm, material: steel, elements: 40}
