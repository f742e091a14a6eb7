// The named scalar metrics of a run (objectives, constraints, comparisons
// and nightly regressions name them). Every single run writes them as
// metrics.json (results/README.md); every sweep or optimisation evaluation
// stores them in its row.
//
// Metrics (absent when the analysis did not run):
//   stability.stable (1/0), stability.min_damping_ratio,
//   stability.spectral_abscissa_max_per_s, stability.max_stable_freq_hz,
//   stability.unstable_above_band_max, closed_loop.states,
//   stability.ks_min_damping_ratio and stability.ks_abscissa_per_s (smooth
//   Kreisselmeier-Steinhauser aggregates over all in-band modes and speeds, for
//   Ipopt; the plain min/max are non-smooth where the extreme mode changes, so
//   derivative-free optimisers should use those, gradient-based ones these),
//   sensitivity.peak_max, voltage.peak_max_V, voltage.margin_min,
//   current.peak_max_A, current.margin_min, force.demand_ratio_max (peak
//   force demand over load capacity), displacement.ratio_max,
//   actuator.load_capacity_N (smallest over bearings), actuator.copper_loss_W
//   (sum), actuator.bias_flux_T (largest), actuator.bias_flux_ratio (largest
//   B0/Bsat), actuator.ki_N_per_A
//   and actuator.ks_N_per_m (first bearing), modal.f1_hz ... modal.f12_hz (first
//   modal speed), campbell.modes.
//
#pragma once

#include <map>
#include <string>

namespace ambsynth {

struct Study;
struct RunResults;

/// Named metrics of one run of a study's analyses.
std::map<std::string, double> Metrics(const Study& study, const RunResults& results);

}  // namespace ambsynth
