// Writes a run directory atomically: everything goes to a staging directory
// next to the target, which is renamed into place only when complete, so a
// failed or killed run never leaves a half-written result directory.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ambsynth/core/files.h"
#include "ambsynth/core/provenance.h"  // UtcNowIso
#include "ambsynth/study/runner.h"

namespace ambsynth {

struct RunOutputInfo {
  std::string study_file;
  std::string run_id;
  std::vector<std::string> overrides;
  std::string config_hash;
  /// UTC ISO 8601 start of the run (summary.json `started`); empty: the
  /// analyses' start estimated from their wall time.
  std::string started;
};

/// The identity and provenance keys every summary.json starts with (single
/// runs, sweeps, optimisations, fits): study, run_id, study_file,
/// ambsynth_version, ambsynth_revision, machine {hostname, cores}, started,
/// finished (now).
nlohmann::json SummaryHeader(const std::string& study, const std::string& run_id,
                             const std::string& study_file, const std::string& started);

/// A run id "YYYYMMDDTHHMMSSZ-xxxxxxxx" from the current UTC time and a hash.
std::string MakeRunId(const std::string& config_hash);

/// FNV-1a 64-bit hash of a text, as 16 hex digits.
std::string HashText(const std::string& text);

/// Output directories (README "Output directories"). Every result directory
/// the tool writes (a run, an export, a sweep, an optimisation, a fit) holds
/// the marker file kRunMarker: JSON {"kind": "run"|"export"|"sweep", "files":
/// [...]} listing, for runs and exports, every file the tool wrote there. The
/// tool deletes nothing else: a run or an export replaces only a directory
/// that is absent, empty, or marked as the same kind and holding nothing but
/// its listed files; anything else at `--out` (a file, a foreign or non-empty
/// directory, a directory with a file the user added) is refused with exit 2.
/// (kRunMarker, NormaliseOutDir: core/files.h.)

/// Throws InputError (exit 2, naming `dir` and what is in the way) unless a
/// complete result of `kind` may be written to `dir` (rules above).
void CheckReplaceable(const std::string& dir, const std::string& kind);

/// Runs `write` on a fresh staging directory next to `dir` (".NAME.partial-PID";
/// stale ones of dead processes are removed first), adds the marker and
/// renames it to `dir` when `write` returns, replacing `dir` only when
/// CheckReplaceable allows it (checked before `write` and again before the
/// rename). On an exception the staging directory is removed and the
/// exception propagates. Used by every writer of a complete result directory
/// (runs: kind "run", exports: kind "export").
void WriteStaged(const std::string& dir, const std::string& kind,
                 const std::function<void(const std::string& stage)>& write);

/// The verdict of a run in a few lines for the console (and the report's key
/// results): the closed loop stable or unstable over the speed range with the
/// worst mode, the sensitivity zone (or "not applicable"), the peak coil
/// voltage and current against their limits, the orbit against the clearance.
/// `ok` false marks a line an engineer must not sign (printed as an error).
struct VerdictLine {
  bool ok = true;
  std::string text;
};
std::vector<VerdictLine> VerdictLines(const Study& study, const RunResults& results);

/// Writes all tables, summary.json and report.html (report/html_report.h; a
/// report failure is only a warning) to `dir` (replacing an existing run there).
void WriteRunDirectory(const std::string& dir, const Study& study, const RunResults& results,
                       const RunOutputInfo& info);

}  // namespace ambsynth
