# Test study of the time_simulation module (tests/analyses/time_simulation_test.cc):
# time_switch.yaml under the sensor runout of time_steady.yaml (1X, 2X, 5X)
# instead of the load, through both notch switches by 0.11 s and then held at
# 5000 rpm until the transients have died out.
study: {name: time_switch_runout, description: "steady state after notch schedule switches"}
include: time_switch.yaml
analyses:
  time_simulation:
    speed: {time: [0 s, 0.05 s, 0.06 s, 0.1 s, 0.11 s, 0.6 s],
            speed: [2000 rpm, 2000 rpm, 3500 rpm, 3500 rpm, 5000 rpm, 5000 rpm]}
    runout: true
    inputs: []
