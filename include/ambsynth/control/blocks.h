// Controller blocks (SISO), each an immutable StateSpace realising a
// documented transfer function. Frequencies in rad/s, times in s.
//
//   ProportionalBlock  P(s)   = Kp / (tau s + 1)              (tau = 0: Kp)
//   DerivativeBlock    D(s)   = Kd s / (tau s + 1)^2          (tau > 0)
//   IntegratorBlock    I(s)   = Kint / (tau_int s + 1)        (tau_int > 0; the
//                               seed's approximation of Kint / s, eq. 33)
//   LeadBlock          L(s)   = Kld (s - z0) / (s - p0)       (z0, p0 < 0: stable,
//                               minimum phase; seed eq. 31)
//   LeadFromCentre     the lead with unit DC gain whose maximum phase lead sits
//                      at `centre` and whose high- to low-frequency gain ratio
//                      is `gain` (> 1): z0 = -centre / sqrt(gain),
//                      p0 = -centre * sqrt(gain), Kld = gain; the maximum lead
//                      is asin((gain - 1) / (gain + 1)). This is how
//                      ambsynth reads the seed's "centre frequencies 10,000,
//                      6630, 7812 rad/s with gains 18, 4, 6". Configs give
//                      `gain` as this ratio (`gain_as: ratio`, the default)
//                      or in dB (`gain_as: dB`: gain = 20 log10 g, so
//                      g = 10^(gain / 20), > 0 dB); LeadSpec stores g.
//   NotchBlock         N(s)   = (s^2 + w0^2) / (s^2 + (w0 / Q) s + w0^2)
//                      (seed eq. 32): zero gain at w0, -3 dB width w0 / Q.
//   LowPassBlock       first order w / (s + w); order 2: Butterworth
//                      w^2 / (s^2 + sqrt(2) w s + w^2).
//   PadeDelay          e^{-s T} by the (order, order) Pade approximant
//                      sum_k c_k (-sT)^k / sum_k c_k (sT)^k,
//                      c_k = (2n - k)! n! / ((2n)! k! (n - k)!); order 0: 1.
//
// Realisations are scaled state-space forms whose entries are of the order of
// the block's own frequencies (the notch's largest entry is w0, not w0^2; the
// Pade form is a frequency-scaled companion form), for conditioning.
// Each factory throws std::invalid_argument("field: why") on: tau < 0 (P) or
// tau <= 0 (D); tau_int <= 0; a lead zero z0 or pole p0 >= 0 (both must lie in
// the left half-plane; |p0| > |z0| is not required, so a "lead" may be a lag);
// kld = 0; LeadFromCentre centre <= 0 or gain <= 1; w0 <= 0 or q <= 0;
// lowpass <= 0 or lowpass_order not 1 or 2; delay < 0 or delay_order outside
// 0..8; non-finite gains.
//
// The *Tf functions evaluate the same transfer functions directly from the
// formulas above (tests compare the realisations against them).
#pragma once

#include <complex>

#include "ambsynth/control/state_space.h"

namespace ambsynth {

StateSpace ProportionalBlock(double kp, double tau);
StateSpace DerivativeBlock(double kd, double tau);
StateSpace IntegratorBlock(double kint, double tau_int);
StateSpace LeadBlock(double kld, double z0, double p0);
StateSpace LeadFromCentre(double centre, double gain);
StateSpace NotchBlock(double w0, double q);
StateSpace LowPassBlock(double w, int order);
StateSpace PadeDelay(double delay, int order);

std::complex<double> ProportionalTf(double kp, double tau, std::complex<double> s);
std::complex<double> DerivativeTf(double kd, double tau, std::complex<double> s);
std::complex<double> IntegratorTf(double kint, double tau_int, std::complex<double> s);
std::complex<double> LeadTf(double kld, double z0, double p0, std::complex<double> s);
std::complex<double> NotchTf(double w0, double q, std::complex<double> s);
std::complex<double> LowPassTf(double w, int order, std::complex<double> s);
std::complex<double> PadeTf(double delay, int order, std::complex<double> s);

}  // namespace ambsynth
