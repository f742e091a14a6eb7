// The counted verdict against the full model on the benchmark's whole set
// (tests/testutil/verdict_reference.h): Latin-hypercube designs over Kp 0-80,
// Kd 0-0.05 s and 0-20,000 rpm, pairs 0.5 % either side of the stability
// boundary, and designs with random actuator geometry; prints the counts and
// the mismatches (exit 1 when there is one).
//
//   build/tests/verdict_agreement [lhs boundary_pairs geometry]   (500 50 100)
#include <cstdio>
#include <cstdlib>
#include <string>

#include "testutil/verdict_reference.h"

int main(int argc, char** argv) {
  using namespace ambsynth::testing;
  const int lhs = argc > 1 ? std::atoi(argv[1]) : 500;
  const int pairs = argc > 2 ? std::atoi(argv[2]) : 50;
  const int geometry = argc > 3 ? std::atoi(argv[3]) : 100;
  VerdictReference ref(std::string(AMBSYNTH_SOURCE_DIR) + "/studies/flywheel_rootlocus.yaml");
  struct Tally {
    int designs = 0, unstable = 0, mismatches = 0, uncertified = 0, refined = 0, full_eigen = 0;
  };
  const auto run = [&](const char* name, const std::vector<VerdictCase>& cases) {
    Tally t;
    for (const auto& c : cases) {
      const VerdictOutcome o = ref.Check(c);
      ++t.designs;
      if (o.full > 0) ++t.unstable;
      if (!o.certified) ++t.uncertified;
      if (o.refined > 0) ++t.refined;
      if (o.full_eigen) ++t.full_eigen;
      if (o.counted_stable != (o.full == 0)) {
        ++t.mismatches;
        std::printf(
            "MISMATCH %s: kp %.6g kd %.6g rpm %.6g turns x%.4f bias x%.4f: counted %d/%d, "
            "full %d\n",
            name, c.kp, c.kd, c.rpm, c.turns, c.bias, o.counted[0], o.counted[1], o.full);
      }
    }
    std::printf(
        "%-9s designs %4d  unstable (full model) %4d  uncertified counts %3d  close calls "
        "refined %3d  dense full model %2d  mismatches %d\n",
        name, t.designs, t.unstable, t.uncertified, t.refined, t.full_eigen, t.mismatches);
    std::fflush(stdout);
    return t.mismatches;
  };
  int bad = run("lhs", VerdictReference::LatinHypercube(lhs, 2026, false));
  bad += run("boundary", ref.BoundaryCases(pairs, 0.005, 2027));
  bad += run("geometry", VerdictReference::LatinHypercube(geometry, 2028, true));
  std::printf("total mismatches %d\n", bad);
  return bad == 0 ? 0 : 1;
}
