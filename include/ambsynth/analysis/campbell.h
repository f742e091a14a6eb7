// Campbell diagram with mode tracking, critical speeds and the undamped
// critical speed (UCS) map.
//
// Tracking: modes at neighbouring speeds are paired by the modal assurance
// criterion on all DOFs, rotations weighted by the model's mean element length
// (analysis/modal.h Mac; greedy, highest MAC first, only pairs
// with MAC >= mac_threshold and the same whirl sense unless one is mixed);
// a mode keeps its id across the speed list, an unpaired mode gets a new id.
// Ids are numbered in order of frequency at the first speed.
//
// Critical speeds: for harmonic h, the speeds where a tracked mode's damped
// natural frequency omega_d(Omega) equals h Omega, bracketed on the speed
// grid and then located by safeguarded secant iteration with a fresh modal
// solve at each trial speed (ModalSolver::Solve: with C, Omega G and the
// circulatory Omega Kc; the mode followed by MAC), to 1e-7 relative.
//
// UCS map: for each stiffness k of a log grid, the named springs become
// isotropic k (their damping and all other damping dropped, and with it the
// circulatory stiffness Omega Kc of internal damping) and the
// synchronous critical speeds solve K v = Omega^2 (M - j G) v exactly: in the
// modal basis of that K, Lambda^-1/2 (I - j G_r) Lambda^-1/2 z = Omega^-2 z is
// Hermitian (zheevd); positive eigenvalues give critical speeds, forward and
// backward (a forward conical mode of a disk with Ip > Id has none).
#pragma once

#include <string>
#include <vector>

#include "ambsynth/analysis/modal.h"

namespace ambsynth {

struct CampbellOptions {
  std::vector<double> speeds;  ///< rad/s, ascending
  double mac_threshold = 0.5;
};

struct CampbellResult {
  std::vector<ModalResult> points;    ///< one per speed
  std::vector<std::vector<int>> ids;  ///< ids[s][k] = tracked id of points[s].modes[k]
  int mode_count = 0;                 ///< number of distinct ids
};

CampbellResult Campbell(const ModalSolver& solver, const CampbellOptions& options);

/// Tracking alone, on modal results at ascending speeds (also used by the
/// closed loop). Structural modes pair by MAC as above; modes labelled other
/// than "structure" (controller, sensor, current-loop modes) pair with modes
/// of the same label by nearest frequency (within 10 %).
CampbellResult TrackModes(std::vector<ModalResult> points, double mac_threshold, double mac_length);

struct CriticalSpeed {
  int harmonic = 1;
  int mode = 0;          ///< tracked id
  double speed = 0.0;    ///< rad/s
  double freq_hz = 0.0;  ///< h Omega / 2 pi
  Whirl whirl = Whirl::kMixed;
  bool converged = true;
};

std::vector<CriticalSpeed> CriticalSpeeds(const ModalSolver& solver, const CampbellResult& campbell,
                                          const std::vector<int>& harmonics);

struct UcsOptions {
  std::vector<std::string> springs;  ///< names of the springs whose stiffness varies
  std::vector<double> stiffness;     ///< N/m, grid
  int critical_speeds = 4;           ///< lowest synchronous critical speeds per stiffness
  int modes = 0;                     ///< retained modes (0: all, at most 200)
};

struct UcsPoint {
  double stiffness = 0.0;  ///< N/m
  int order = 0;           ///< 1 = lowest critical speed
  double speed = 0.0;      ///< rad/s
  Whirl whirl = Whirl::kMixed;
};

struct UcsResult {
  std::vector<UcsPoint> points;
  /// Grid stiffnesses without critical speeds, with the reason (e.g. the
  /// suspension is statically unstable: negative stiffness exceeds k).
  std::vector<std::pair<double, std::string>> skipped;
};

/// Throws std::invalid_argument if a spring name is unknown.
UcsResult UcsMap(const RotorModel& model, const UcsOptions& options);

}  // namespace ambsynth
