#include "ambsynth/core/provenance.h"

#include <unistd.h>

#include <ctime>
#include <thread>

#include "ambsynth/version.h"

namespace ambsynth {

Provenance CurrentProvenance() {
  Provenance p;
  p.version = kVersion;
  p.revision = kGitRevision;
  char buf[256] = {};
  p.hostname = gethostname(buf, sizeof(buf) - 1) == 0 ? buf : "unknown";
  p.cores = static_cast<int>(std::thread::hardware_concurrency());
  return p;
}

std::string UtcNowIso() { return UtcIso(std::time(nullptr)); }

std::string UtcIso(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace ambsynth
