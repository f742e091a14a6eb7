# The actuator of the `000` seed (M.S. thesis, see-saw beam on AMBs), section 3:
# a pair of opposed horseshoe electromagnets (pole_angle 0) wired differentially.
#
# From the paper: N = 350 turns of AWG 20 magnet wire per coil, nominal gap
# 2 mm, pole (core) area 1 cm^2 (its eq. 3.3), coil resistance 1.1 ohm (measured
# from the winding, L1183), bias current 0.65 A (L1162), 3.1 A peak current
# (1070.5 ampere-turns in its FEMM study, L1272), ideal iron (eq. 3.3 has only
# the two air gaps). The paper gives L = 3.8 mH (eq. 3.4), 46 Hz electrical
# bandwidth and 9.20 N at 3.1 A.
#
# Its quoted Ki = 11.77 N/A and Ks = 18,000 N/m follow from this geometry only
# at about 3.06 A, not at the 0.65 A bias (2.50 N/A, 813 N/m): see the test
# tests/magnetics/actuator_test.cc and `--set bias_current=3.06A`.
#
# Not in the paper (assumptions, for the warnings only): M-19 saturation knee
# 1.4 T; the see-saw is a one-axis rig, so axes = 1 (two coils).
#
#   ambsynth actuator configs/bearings/seed000_actuator.yaml
turns: 350
gap: 2 mm
pole_area: 1 cm^2
pole_angle: 0 deg
bias_current: 0.65 A
max_current: 3.1 A
saturation_flux_density: 1.4 T
axes: 1
winding:
  resistance: 1.1 ohm
  wire_gauge: 20
