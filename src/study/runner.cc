#include "ambsynth/study/runner.h"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

namespace ambsynth {

ModalOptions MakeModalOptions(const Study& study, double max_frequency_hz) {
  ModalOptions o;
  o.max_frequency_hz = max_frequency_hz;
  o.modes = study.numerics.modes;
  o.check_modes = study.numerics.check_modes;
  o.shift = study.numerics.modal_shift;
  o.refine = study.numerics.refine;
  return o;
}

namespace {
void Accumulate(const ModalResult& r, RunResults* out) {
  out->max_convergence_change = std::max(out->max_convergence_change, r.max_convergence_change);
  out->max_backward_error = std::max(out->max_backward_error, r.max_backward_error);
  if (!r.ok)
    out->warnings.push_back(
        fmt::format("modal solve at {:.6g} rad/s failed: {}", r.speed, r.message));
}
}  // namespace

RunResults RunAnalyses(const Study& study) {
  const auto t0 = std::chrono::steady_clock::now();
  RunResults out;
  out.model = std::make_unique<RotorModel>(study.model);
  const RotorModel& model = *out.model;
  out.warnings = model.warnings();
  for (const auto& b : study.bearings)
    for (const auto& w : BearingWarnings(b))
      out.warnings.push_back(fmt::format("bearing '{}': {}", b.name, w));

  if (study.modal.enabled) {
    ModalSolver solver(model, MakeModalOptions(study, study.modal.max_frequency_hz));
    for (double w : study.modal.speeds) {
      out.modal.push_back(solver.Solve(w));
      Accumulate(out.modal.back(), &out);
    }
    out.retained_modes = solver.retained_modes();
    out.check_modes = solver.check_modes();
    out.analyses.push_back("modal");
  }
  if (study.campbell.enabled) {
    ModalSolver solver(model, MakeModalOptions(study, study.campbell.max_frequency_hz));
    CampbellOptions co;
    co.speeds = study.campbell.speeds;
    co.mac_threshold = study.campbell.mac_threshold;
    out.campbell = Campbell(solver, co);
    for (const auto& p : out.campbell.points) Accumulate(p, &out);
    out.retained_modes = std::max(out.retained_modes, solver.retained_modes());
    out.check_modes = std::max(out.check_modes, solver.check_modes());
    out.analyses.push_back("campbell");
    if (study.critical_speeds.enabled) {
      // Only confirmed crossings are reported; the others are warnings.
      for (const auto& c : CriticalSpeeds(solver, out.campbell, study.critical_speeds.harmonics)) {
        if (c.converged) {
          out.critical_speeds.push_back(c);
        } else {
          out.warnings.push_back(fmt::format(
              "possible {}X crossing of mode {} near {:.1f} rpm not confirmed (the tracked mode "
              "jumps there; refine the speed grid)",
              c.harmonic, c.mode, c.speed * 60.0 / (2.0 * 3.14159265358979323846)));
        }
      }
      out.analyses.push_back("critical_speeds");
    }
  }
  if (study.ucs.enabled) {
    out.ucs = UcsMap(model, study.ucs.options);
    for (const auto& [k, why] : out.ucs.skipped)
      out.warnings.push_back(
          fmt::format("ucs_map: no critical speeds at k = {:.4g} N/m: {}", k, why));
    out.analyses.push_back("ucs_map");
  }
  if (out.max_convergence_change > 1e-2)
    out.warnings.push_back(fmt::format(
        "in-band eigenvalues changed by up to {:.2e} (relative) between {} and {} retained modes; "
        "raise numerics.modes",
        out.max_convergence_change, out.check_modes, out.retained_modes));
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ambsynth
