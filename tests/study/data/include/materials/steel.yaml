# Structural steel.
name: steel
E: 211 GPa
nu: 0.3
density: 7810 kg/m^3
