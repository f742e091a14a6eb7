# The `002` seed's final controller (sec. 4.2-4.4), one chain per bearing axis.
#   PID: Kp = 8, Kd = 0.0008, Kint = 80, tau_int = 50 s (L735, L767), controller
#   cut-off 1100 Hz on P and D (eqs. 29-30, L556); leads centred at 10,000, 6630
#   and 7812 rad/s with gains 18, 4 and 6 (L565-566); notches Q = 10 (L497-498)
#   tracking 1X, 6X, 11X, 12X, 13X and fixed at 7500 and 10,500 rad/s (L560-563);
#   the 1X notch on from 8000 rpm and the 7500 rad/s notch on from 16,000 rpm
#   (L570-573).
#
# The lead gains, read in dB (`gain_as: dB`). Eq. (31) gives a lead as
# Kld (s - z0)/(s - p0); the text gives only "centre frequencies ... and gains".
# ambsynth reads a centre/gain lead as the unit-DC-gain lead whose maximum phase
# lead sits at the centre with high-/low-frequency gain ratio g (control/blocks.h
# LeadFromCentre); `gain_as` says whether the seed's number is g (ratio) or
# 20 log10 g (dB). studies/flywheel_lead_readings.yaml runs both on the flywheel
# (its header has the numbers). The evidence for dB:
#  - ratio gives the three leads a high-frequency gain of 18 x 4 x 6 = 432
#    (52.7 dB): the PID + leads' gain at 5.5 kHz is 74 times its gain at 10 Hz,
#    against the seed's own 1100 Hz cut-off "due to noise amplification" (L555-557)
#    and its Bode plot "decreasing steeply" after 13X = 4.3 kHz (L697-698); dB
#    gives 7.94 x 1.58 x 2.00 = 25 (28 dB), 6 times at 5.5 kHz, the leads' poles
#    at 4.5, 1.3 and 1.8 kHz, so the gain falls after about 4.5 kHz;
#  - with ratio the loop on this model is unstable over every retained mode
#    (the rotor's 2.7-3.2 kHz bending modes, which that gain reaches), with the
#    seed's Kd and with the flagship's, so no steady state and no coil voltage
#    exist; with dB it is stable and the coil voltage at 20,000 rpm is 62-98 V
#    (the seed: about 120 V, L751-753);
#  - the seed's notches (11X-13X at 3.7-4.3 kHz at 20,000 rpm) trap harmonics
#    "with high peak values" in the controller output (L626-628): with the ratio
#    reading the controller's gain would peak at 5-7 kHz instead, where no
#    notch sits.
# The ratio reading is kept selectable (`gain_as: ratio`) and is what ambsynth
# used before; studies that want it say so.
#
# Digital implementation: the seed's filters are "processed as first- or second-
# order digital filters" by "bilinear transformations" (L430-434); it gives no
# sample rate. 20 kHz (Nyquist 10 kHz: above every lead pole, fixed notch and the
# seed's 23 runout harmonics up to 7.7 kHz at 20,000 rpm) with a computation delay
# of half a sample (25 us: the command is written mid-period, a common DSP/FPGA
# arrangement); every block Tustin-discretised, prewarped at its own corner
# (control/digital.h).
kp: 8
kd: 0.0008 s
cutoff: 1100 Hz
kint: 80
tau_int: 50 s
leads:
  - {centre: 10000 rad/s, gain: 18, gain_as: dB}
  - {centre: 6630 rad/s, gain: 4, gain_as: dB}
  - {centre: 7812 rad/s, gain: 6, gain_as: dB}
notches:
  - {name: 1X, harmonic: 1, q: 10, on_from: 8000 rpm}
  - {name: 6X, harmonic: 6, q: 10}
  - {name: 11X, harmonic: 11, q: 10}
  - {name: 12X, harmonic: 12, q: 10}
  - {name: 13X, harmonic: 13, q: 10}
  - {name: f7500, centre: 7500 rad/s, q: 10, on_from: 16000 rpm}
  - {name: f10500, centre: 10500 rad/s, q: 10}
digital: {sample_rate: 20 kHz, computation_delay: 25 us}
