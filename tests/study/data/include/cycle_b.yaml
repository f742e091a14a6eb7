nested:
  include: cycle_a.yaml
