# The seed's inertial step load (seed paper 002, sec. 4.4, L705-758) on the
# flagship design (studies/flywheel_baseline.yaml: the same machine, bearings
# and controller): the vehicle manoeuvres, a 0.8 g step acceleration in y
# loads the rotor, and the bearings must hold it. The time simulation
# integrates the flagship's analysed closed loop (160 structural modes, 472
# states, the digital controllers as their delay model) at the 20,000 rpm
# operating speed for 30 s, about six time constants of the integrator's
# slow closed-loop mode (Kint / (tau_int s + 1) with tau_int = 50 s acts as an
# integral gain of Kint / tau_int = 1.6 1/s next to Kp = 8).
#
# Run (from the repository root; about 25 s on 2 idle cores each):
#   ambsynth run studies/flywheel_step_load.yaml --out /tmp/step_load
#   ambsynth run studies/flywheel_step_load.yaml --set controllers.0.kint=0 --out /tmp/step_load_pd
#   ambsynth run studies/flywheel_step_load.yaml --set controllers.0.kp=2 \
#       --set controllers.0.kint=20 --out /tmp/step_load_kp2
# (the second: the seed's comparison without the integrator; the third: the
# seed's soft loop, Kp = 2 and Kint = 20, which touches down: about 2 minutes,
# the contacts need small steps).
#
# What to expect (the runs of 2026-12-22; tests/analyses/flywheel_step_load_test.cc):
#                          this model                 the seed (L735-737, L754-756)
#   with the integrator    peak 21.2 um (right brg),  peak 109.2 um (second brg),
#                          0.65 um at 30 s            12.7 um settled
#   without it             peak 21.6 um (right brg),  peak 119 um,
#                          9.4 um settled             104 um settled
#   (left bearing: 12.8 and 13.6 um peak, 0.55 and 7.6 um at 30 s)
# Without the integrator a slow, lightly damped tilting precession (x and y,
# the two bearings in opposition, a period of several seconds at 20,000 rpm)
# keeps the offset swinging by +-0.1 um around 9.4 um, so the settling
# time is 21 s in both runs. Coil voltage at most 0.3 V and current 3.8 A
# (bias + control): the step asks nothing of the amplifiers.
# The seed's soft loop, Kp = 2 and Kint = 20 (L720-729: "too soft", 254 um):
# here too the rotor reaches the 254 um catcher bearings, the right one at
# 60 ms and the left at 68 ms. At Kp = 2 the loop (stable) keeps a lightly
# damped mode at 3.8 Hz (damping ratio 3.7 %; closed-loop analysis at
# 20,000 rpm), barely stiffer than the bearings' negative stiffness: without
# catchers the step would swing the rotor by +-1.2 mm. The catchers bound the
# swing: it rests on the lower one, is carried across to the upper one and
# back, 27 and 25 touchdowns in the first second (34 each over 30 s), about
# 0.4 s in contact at each, contact forces up to 125 N (1.3 um penetration at
# 1e8 N/m), until the mode has decayed: 1.9 um at 30 s.
# With the actuators' force law and flux linkage (--set
# analyses.time_simulation.actuator=nonlinear): the 0.8 g step with the
# integrator peaks at 21.4 um (right) and 12.9 um (left), 0.7 % above the
# linear loop's (21 um is 4 % of the 508 um gap: the linearisation holds);
# the soft Kp = 2 loop touches down later and harder, the right catcher at
# 62 ms and the left at 75 ms, 38 and 27 touchdowns over 30 s, contact forces
# up to 158 N, 3.6 um left at 30 s: near the catchers' 254 um (half the gap)
# the magnets pull harder than Ks x says.
# The seed's directions hold: the peak is at the second (right) bearing, the
# integrator lowers the peak a little and the settled offset by far. The
# numbers do not, and cannot on this model: its rotor is the seed's rigid-
# body check, 8.9 kg (the 124.5 Hz mode at the seed's Keff), while the seed's
# 104 um of static deflection under 0.8 g at Kp = 8 (stiffness 2 x 4.48e6 -
# 0.88e6 = 8.1e6 N/m) means 841 N, a rotor of about 107 kg (the flagship's
# header, "Seed numbers given up"). The displacements scale with the mass the
# bearings carry: 8.9 kg x 0.8 g = 70 N over 8.1e6 N/m is 8.6 um, the order of
# this model's offset without the integrator. The seed's "settled" 12.7 um
# with a tau_int of 50 s also depends on when it was read; here the offset is
# still falling at 30 s (settling_time_s in summary.json).
#
# The digital controllers run as their continuous delay model. Sampled in
# time instead (--set analyses.time_simulation.digital=sampled: the 20 kHz
# Tustin controllers stepped at every sample, commands held), the first
# 0.3 s give the same peaks to 4e-5 (21.2159 against 21.2167 um at the right
# bearing) at 30 times the cost (81 s against 2.6 s: two integrator restarts
# per sample), so the delay model is this study's choice.
#
# BDF order 2 (integrator.max_order): the loop keeps lightly damped modes up
# to 36 kHz, where the higher BDF orders, which are not A-stable, take small
# steps; order 2 ran 2.3x faster at the same result (to 5e-6).
study:
  name: flywheel_step_load
  description: >-
    The flagship design under the seed's 0.8 g inertial step in y at 20,000 rpm: peak and
    settled rotor-stator displacement at both bearings, with the integrator (and without it
    by --set controllers.0.kint=0).
model: {include: ../configs/rotors/flywheel137.yaml}
numerics:
  modes: 160  # the flagship's
controllers:
  - include: ../configs/controllers/flywheel_flagship.yaml
analyses:
  time_simulation:
    speed: 20000 rpm
    duration: 30 s
    output_step: 1 ms
    integrator: {max_order: 2}
    inputs:
      - {signal: acceleration.y, step: 0.8 gn, at: 5 ms}
    # Catcher bearings at the 254 um clearance of the bearing file: the CFRP
    # rotor's bore (214.9 mm) runs on them, so the surface is the inner one.
    # Stiffness and damping of a preloaded ball-bearing catcher, assumed.
    catcher: {stiffness: 1e8 N/m, damping: 1000 N*s/m, friction: 0.1,
              journal_radius: 107.45 mm, surface: inner}
    outputs: [disp.brg_left.x, disp.brg_left.y, disp.brg_right.x, disp.brg_right.y,
              current.brg_left.y, current.brg_right.y, voltage.brg_left.y, voltage.brg_right.y]
