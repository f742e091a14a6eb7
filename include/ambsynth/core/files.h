// Files the tool writes: atomic replacement through a temporary name unique to
// the process, and the clean-up of temporaries left by processes that died.
//
// Every temporary is named ".NAME.<tag>-PID" next to NAME, so two processes
// never share one and a later process can tell a dead writer's leftover (its
// PID is gone) from a live one's work in progress.
#pragma once

#include <cstdint>
#include <string>

namespace ambsynth {

/// ".NAME.<tag>-PID" in the directory of `path` (tag e.g. "tmp", "partial").
std::string TemporaryName(const std::string& path, const std::string& tag);

/// Whether a process with this id exists (kill(pid, 0); EPERM counts as alive).
bool ProcessAlive(long pid);

/// Writes `text` to `path` through TemporaryName(path, "tmp") and a rename, so
/// that readers see the old file or the whole new one. Throws InputError
/// naming `path` when it cannot be written (e.g. disk full, `path` a
/// directory); the temporary is removed on every failure path.
void WriteFileAtomically(const std::string& path, const std::string& text);

/// Removes ".NAME.<tag>-PID" entries of `dir` (files or directories) whose
/// PID is not a live process, for every NAME when `name` is empty. Returns how
/// many were removed. Errors are ignored (clean-up is best effort).
int RemoveStaleTemporaries(const std::string& dir, const std::string& name,
                           const std::string& tag);

/// The marker file of every result directory the tool writes
/// (report/run_output.h, README "Output directories").
inline constexpr const char* kRunMarker = ".ambsynth-run";

/// `--out DIR` as used: "." segments and trailing separators removed
/// lexically ("DIR/" and "DIR/." name DIR); "", "." and paths ending in ".."
/// made absolute (so that the directory has a name). InputError (exit 2) when
/// the result would be the file-system root.
std::string NormaliseOutDir(const std::string& out);

/// Whether `dir` is the current working directory or one of its parents
/// (lexically, after making it absolute): never a result directory.
bool ContainsCurrentDirectory(const std::string& dir);

/// Throws std::invalid_argument ("PATH: not a regular file ...", "PATH: N
/// bytes, more than ...") unless `path` is a regular file of at most
/// `max_bytes`: an input file named by a study (fit data, imported matrices)
/// must not be a device, a FIFO or a directory, which would otherwise be read
/// without end or block.
void CheckInputFile(const std::string& path, std::uintmax_t max_bytes);

}  // namespace ambsynth
