# Valid bearing that tests/study/bad_bearing_test.cc mutates line by line.
actuator:
  turns: 140
  gap: 0.508 mm
  pole_area: 6 cm^2
  pole_angle: 22.5 deg
  bias_current: 3.077 A
  saturation_flux_density: 1.5 T
  max_current: 7 A
  winding:
    wire_gauge: 18
    mean_turn_length: 125 mm
    temperature: 20 degC
amplifier:
  gain: 0.5418 A/V
  bandwidth: 2 kHz
  max_voltage: 150 V
sensor:
  gain: 7874 V/m
  bandwidth: 10 kHz
equivalent_pd:
  kp: 6
  kd: 0.0002 s
