# The `002` seed's final controller (sec. 4.2-4.4), one chain per bearing axis.
#   PID: Kp = 8, Kd = 0.0008, Kint = 80, tau_int = 50 s (L735, L767), controller
#   cut-off 1100 Hz on P and D (eqs. 29-30, L556); leads centred at 10,000, 6630
#   and 7812 rad/s with gains 18, 4 and 6 (L565-566; read as unit-DC-gain leads
#   whose high/low gain ratio is the gain, see include/ambsynth/control/blocks.h);
#   notches Q = 10 (L497-498) tracking 1X, 6X, 11X, 12X, 13X and fixed at 7500 and
#   10,500 rad/s (L560-563); the 1X notch on from 8000 rpm and the 7500 rad/s notch
#   on from 16,000 rpm (L570-573).
kp: 8
kd: 0.0008 s
cutoff: 1100 Hz
kint: 80
tau_int: 50 s
leads:
  - {centre: 10000 rad/s, gain: 18}
  - {centre: 6630 rad/s, gain: 4}
  - {centre: 7812 rad/s, gain: 6}
notches:
  - {name: 1X, harmonic: 1, q: 10, on_from: 8000 rpm}
  - {name: 6X, harmonic: 6, q: 10}
  - {name: 11X, harmonic: 11, q: 10}
  - {name: 12X, harmonic: 12, q: 10}
  - {name: 13X, harmonic: 13, q: 10}
  - {name: f7500, centre: 7500 rad/s, q: 10, on_from: 16000 rpm}
  - {name: f10500, centre: 10500 rad/s, q: 10}
