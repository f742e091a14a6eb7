// Kreisselmeier-Steinhauser smooth maximum, KS(v) = (1/rho) ln sum exp(rho v_i),
// computed shifted by the true maximum (no overflow). max(v) <= KS(v) <=
// max(v) + ln(N)/rho. Used for the smooth stability aggregates of the study
// metrics (engine/sweep.h) and their reconstruction from a run directory
// (report/run_dir.h), with the same rho.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace ambsynth {

/// rho of stability.ks_min_damping_ratio (on damping ratios) and of
/// stability.ks_abscissa_per_s (on real parts, in s).
inline constexpr double kKsRhoDamping = 1000.0;
inline constexpr double kKsRhoAbscissa = 1.0;

inline double KsMax(const std::vector<double>& v, double rho) {
  double top = -std::numeric_limits<double>::infinity();
  for (double x : v) top = std::max(top, rho * x);
  double sum = 0.0;
  for (double x : v) sum += std::exp(rho * x - top);
  return (top + std::log(sum)) / rho;
}

}  // namespace ambsynth
