// Where and with what a result was computed: recorded in every summary.json
// (single runs, sweeps and optimisations) and shown in the reports.
#pragma once

#include <ctime>
#include <string>

namespace ambsynth {

struct Provenance {
  std::string version;   ///< project version
  std::string revision;  ///< `git describe --always --dirty` at configure time, or "unknown"
  std::string hostname;  ///< "unknown" when it cannot be read
  int cores = 0;         ///< hardware threads
};

Provenance CurrentProvenance();

/// A time in UTC as ISO 8601 (YYYY-MM-DDTHH:MM:SSZ), and now.
std::string UtcIso(std::time_t t);
std::string UtcNowIso();

}  // namespace ambsynth
