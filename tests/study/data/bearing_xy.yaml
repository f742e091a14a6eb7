# Bearing fixture with per-axis sensors (tests/study/bad_controller_test.cc).
actuator:
  turns: 140
  gap: 0.508 mm
  pole_area: 6 cm^2
  pole_angle: 22.5 deg
  bias_current: 3.077 A
  winding: {resistance: 0.37 ohm}
amplifier: {gain: 0.5418 A/V, bandwidth: 2 kHz, max_voltage: 150 V}
sensor_x: {gain: 7874 V/m, bandwidth: 10 kHz}
sensor_y: {gain: 7874 V/m, bandwidth: 10 kHz}
