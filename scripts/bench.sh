#!/usr/bin/env bash
# Builds and runs the benchmarks. Each reports a ratio against a baseline
# measured in the same run (see tests/benchmarks/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/tests/bench_campbell --benchmark_counters_tabular=true "$@"
./build/tests/bench_closed_loop --benchmark_counters_tabular=true "$@"
./build/tests/bench_harmonic --benchmark_counters_tabular=true "$@"
./build/tests/bench_sweep --benchmark_counters_tabular=true "$@"
# One closed-loop verdict after a controller change, a geometry change and
# with nothing cached, against dense dgeevx of the full matrix (speedup_min:
# target >= 1000 after a controller change, >= 50 after a geometry change
# (GeometryChangePorts, the continuous delay model; GeometryChange: the
# sampled-data loop, which admits no low-rank update); ratio_to_solve <= 1
# for an isolated design).
OPENBLAS_NUM_THREADS=1 ./build/tests/bench_verdict --benchmark_counters_tabular=true "$@"
# The seed's whole root-locus search (24,786 verdicts) in wall time, against
# the eigen verdict on a 6 x 6 share of the same grid measured in this run
# (per verdict). Target: under 30 s on an idle 2-core machine.
out=$(mktemp -d)
t0=$(date +%s.%N)
./build/ambsynth run studies/flywheel_rootlocus.yaml --out "$out/scan" --jobs 2 > /dev/null
t1=$(date +%s.%N)
./build/ambsynth run studies/flywheel_rootlocus.yaml --out "$out/eigen" --jobs 2 \
  --set analyses.closed_loop.verdict=eigen --set sweep.variables.kp.points=6 \
  --set sweep.variables.kd.points=6 > /dev/null
t2=$(date +%s.%N)
python3 - "$t0" "$t1" "$t2" <<'PY'
import sys
t0, t1, t2 = map(float, sys.argv[1:])
scan, eigen = t1 - t0, t2 - t1
print(f"rootlocus scan: 24786 verdicts in {scan:.1f} s wall (target < 30 s); "
      f"eigen verdicts: {eigen / 216 * 1e3:.1f} ms per verdict, counted: "
      f"{scan / 24786 * 1e3:.2f} ms per verdict, ratio {eigen / 216 / (scan / 24786):.0f}x")
PY
rm -rf "$out"
# The sparse modal basis: generated models of 5372, 10732 and 20380 DOF
# (scripts/make_large_model.py), open-loop modal analysis and a closed-loop
# verdict, wall time (min of 3) against the first size, and that growth over
# n log n (<= about 1: no worse than linear x log).
python3 - "$PWD" <<'PY'
import math, os, subprocess, sys, tempfile, time
src = sys.argv[1]
env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
rows = []
with tempfile.TemporaryDirectory() as d:
    for f in (10, 20, 38):
        study = os.path.join(d, f"x{f}.yaml")
        out = subprocess.run(["python3", f"{src}/scripts/make_large_model.py", str(f), study],
                             capture_output=True, text=True, check=True).stdout
        dof = int(out.split(": ")[1].split()[0])
        best = 1e300
        for rep in range(3):
            t0 = time.monotonic()
            subprocess.run([f"{src}/build/ambsynth", "run", study, "--out",
                            os.path.join(d, f"r{f}_{rep}")], env=env, check=True,
                           capture_output=True)
            best = min(best, time.monotonic() - t0)
        rows.append((dof, best))
n0, t0 = rows[0]
for n, t in rows:
    growth = (t / t0) / (n * math.log(n) / (n0 * math.log(n0)))
    print(f"sparse modal + verdict: {n:6d} DOF  {t:6.2f} s  x{t / t0:4.2f} time, "
          f"x{n / n0:4.2f} DOF, growth / (n log n) {growth:4.2f}")
PY
# Counted verdicts against the full model: 500 Latin-hypercube designs, 50
# pairs either side of the stability boundary, 100 with random actuator
# geometry (about 12 minutes on one core); prints the mismatches (must be 0).
OPENBLAS_NUM_THREADS=1 ./build/tests/verdict_agreement 500 50 100
