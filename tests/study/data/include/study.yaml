# A study built from component files (config_test). The model comes from
# components/rotor.yaml, which pulls its material from ../materials/steel.yaml;
# the model name below overrides the component's.
study: {name: ffbeam_inc}
model:
  include: components/rotor.yaml
  name: ffbeam-overridden
analyses:
  modal: {speed: 0 rpm, max_frequency: 2000 Hz}
  campbell: {speeds: {from: 0 rpm, to: 20000 rpm, points: 5}, max_frequency: 500 Hz}
  critical_speeds: {harmonics: [1]}
