# Include cycle: cycle_a -> cycle_b -> cycle_a.
include: cycle_b.yaml
from_a: 1
