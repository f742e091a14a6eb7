#!/usr/bin/env python3
"""Compares two trees of ambsynth outputs file by file (scripts/same_results.sh).

    python3 scripts/compare_outputs.py REF_DIR NEW_DIR

Every file under REF_DIR must exist under NEW_DIR with the same content and no
file may be added, except what identifies a run rather than its result:

- JSON (summary.json, metrics.json, index.json, ...): compared as parsed
  values after removing the keys `run_id`, `started`, `finished`,
  `elapsed_s`, `ambsynth_version`, `ambsynth_revision`, `machine`,
  `config_hash`, `written_by`, `study_file`, `data_file`, `run_dir` (paths
  and times).
  Numbers must be equal as written (the outputs print 10 or 17 significant
  digits: a change in the last printed digit is a difference).
- CSV: compared cell by cell after dropping the columns `seconds`.
- report.html, compare.html, store.sqlite (and its -wal/-shm), .lock, and
  the *.log and *.rc files of scripts/same_results.sh: not compared (they embed times and run ids; the store's rows are the
  evaluations.csv and summary.json that are compared).
- anything else (.txt, .mtx, .sets): compared as bytes.

Exit code 0 when the trees are the same, 1 with a list of the differences
(at most 20 per file) otherwise.
"""
import csv
import json
import os
import sys

IGNORED_KEYS = {
    "run_id", "started", "finished", "elapsed_s", "ambsynth_version",
    "ambsynth_revision", "machine", "config_hash", "written_by", "study_file",
    "data_file", "run_dir",
}
IGNORED_FILES = {"report.html", "compare.html", "store.sqlite", "store.sqlite-wal",
                 "store.sqlite-shm", ".lock", ".complete"}
IGNORED_COLUMNS = {"seconds"}


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in IGNORED_KEYS}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def json_diff(a, b, path, out):
    if len(out) >= 20:
        return
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a:
                out.append(f"{path}.{k}: added ({json.dumps(b[k])[:80]})")
            elif k not in b:
                out.append(f"{path}.{k}: removed (was {json.dumps(a[k])[:80]})")
            else:
                json_diff(a[k], b[k], f"{path}.{k}", out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(a)} items, now {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            json_diff(x, y, f"{path}[{i}]", out)
    elif a != b or type(a) is not type(b):
        out.append(f"{path}: {json.dumps(a)[:80]} -> {json.dumps(b)[:80]}")


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return [], []
    header = rows[0]
    keep = [i for i, h in enumerate(header) if h not in IGNORED_COLUMNS]
    return [header[i] for i in keep], [[r[i] if i < len(r) else None for i in keep]
                                       for r in rows[1:]]


def compare_file(ref, new, rel):
    name = os.path.basename(rel)
    out = []
    if name.endswith(".json") or name == ".ambsynth-run":
        with open(ref) as f:
            a = strip(json.load(f))
        with open(new) as f:
            b = strip(json.load(f))
        if name == ".ambsynth-run":  # the list of files written, in any order
            for v in (a, b):
                if isinstance(v.get("files"), list):
                    v["files"] = sorted(v["files"])
        json_diff(a, b, "", out)
    elif name.endswith(".csv"):
        ha, ra = read_csv(ref)
        hb, rb = read_csv(new)
        if ha != hb:
            out.append(f"header {ha} -> {hb}")
        else:
            if len(ra) != len(rb):
                out.append(f"{len(ra)} rows, now {len(rb)}")
            for i, (x, y) in enumerate(zip(ra, rb)):
                for h, u, v in zip(ha, x, y):
                    if u != v and len(out) < 20:
                        out.append(f"row {i + 2} column {h}: {u} -> {v}")
    else:
        with open(ref, "rb") as f:
            a = f.read()
        with open(new, "rb") as f:
            b = f.read()
        if a != b:
            out.append("contents differ")
    return out


def files(root):
    found = set()
    for d, _, names in os.walk(root):
        for n in names:
            if n in IGNORED_FILES or ".tmp-" in n or n.endswith((".log", ".rc")):
                continue
            found.add(os.path.relpath(os.path.join(d, n), root))
    return found


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    ref, new = sys.argv[1], sys.argv[2]
    fa, fb = files(ref), files(new)
    problems = []
    for rel in sorted(fa - fb):
        problems.append(f"{rel}: missing")
    for rel in sorted(fb - fa):
        problems.append(f"{rel}: added")
    compared = 0
    for rel in sorted(fa & fb):
        diff = compare_file(os.path.join(ref, rel), os.path.join(new, rel), rel)
        compared += 1
        for d in diff:
            problems.append(f"{rel}: {d}")
    for p in problems:
        print(p)
    print(f"{compared} files compared, {len(problems)} difference(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
