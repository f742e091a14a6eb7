#!/usr/bin/env python3
"""Independent check of an `ambsynth export` analysis directory with SciPy.

Reads analysis/A.mtx (the model the verdict is taken from) with
scipy.io.mmread, computes its eigenvalues with scipy.linalg.eigvals (LAPACK
geev), and checks that
  - every eigenvalue lies in the open unit disk (sampled data, T > 0) or the
    open left half-plane (continuous), i.e. the loop is stable by SciPy too,
    and the export's own verdict (index.json `stable`) says the same;
  - every SciPy eigenvalue matches one of the tool's modes (analysis/modes.csv,
    lambda; z = exp(lambda T) for sampled data) or its conjugate to `rtol`.
Usage: export_scipy_check.py EXPORT_DIR [rtol]
Exit 0 when all holds, 1 otherwise (the reason on stderr).
"""
import csv
import json
import sys

import numpy as np
import scipy.io
import scipy.linalg


def main():
    d = sys.argv[1]
    rtol = float(sys.argv[2]) if len(sys.argv) > 2 else 1e-8
    idx = json.load(open(d + "/analysis/index.json"))
    A = scipy.io.mmread(d + "/analysis/A.mtx").toarray()
    if A.shape != (len(idx["states"]), len(idx["states"])):
        print(f"A is {A.shape}, index.json names {len(idx['states'])} states", file=sys.stderr)
        return 1
    T = float(idx.get("sample_period_s", 0.0))
    ev = scipy.linalg.eigvals(A)
    lam = []
    with open(d + "/analysis/modes.csv") as f:
        for row in csv.DictReader(f):
            lam.append(complex(float(row["real_per_s"]), float(row["imag_rad_per_s"])))
    lam = np.array(lam)
    tool = np.exp(lam * T) if T > 0 else lam
    tool = np.concatenate([tool, np.conj(tool)])
    worst = 0.0
    for v in ev:
        err = np.min(np.abs(tool - v)) / max(abs(v), 1e-3)
        worst = max(worst, err)
    stable = bool(np.all(np.abs(ev) < 1.0)) if T > 0 else bool(np.all(ev.real < 0))
    measure = np.max(np.abs(ev)) if T > 0 else np.max(ev.real)
    print(f"states {A.shape[0]}, sample period {T} s, SciPy: "
          f"{'max |z|' if T > 0 else 'max Re'} = {measure:.12g}, stable = {stable}; "
          f"worst relative mismatch to the tool's modes {worst:.3e}")
    if not stable or not idx["stable"]:
        print("not stable (SciPy or the export's verdict)", file=sys.stderr)
        return 1
    if worst > rtol:
        print(f"eigenvalues differ by {worst:.3e} > {rtol}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
