// Writes a run directory atomically: everything goes to a staging directory
// next to the target, which is renamed into place only when complete, so a
// failed or killed run never leaves a half-written result directory.
#pragma once

#include <functional>
#include <string>
#include <vector>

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

/// A run id "YYYYMMDDTHHMMSSZ-xxxxxxxx" from the current UTC time and a hash.
std::string MakeRunId(const std::string& config_hash);

/// FNV-1a 64-bit hash of a text, as 16 hex digits.
std::string HashText(const std::string& text);

/// Runs `write` on a fresh staging directory next to `dir` and renames it to
/// `dir` (replacing it) when `write` returns; on an exception the staging
/// directory is removed and the exception propagates. Used by every writer of
/// a complete result directory (runs, exports).
void WriteStaged(const std::string& dir,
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
