"""Compare two report.json files: every verdict, and every number to a relative tolerance.

    python benchmarks/compare_reports.py BEFORE/report.json AFTER/report.json [--rtol 1e-9]

Prints each difference (path, before, after) and a summary line; exit status 1 when anything differs.
Strings are compared exactly except for the wall-clock fields (keys ending in 'seconds' or named 'elapsed').
"""
import argparse
import json
import math
import sys

IGNORED = ("seconds", "elapsed", "wall", "took", "time_s")


def walk(a, b, path, rtol, out, counts):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if any(k.endswith(s) for s in IGNORED):
                continue
            if k not in a or k not in b:
                out.append((f"{path}/{k}", a.get(k, "<missing>"), b.get(k, "<missing>")))
                continue
            walk(a[k], b[k], f"{path}/{k}", rtol, out, counts)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append((path, f"{len(a)} items", f"{len(b)} items"))
            return
        for i, (x, y) in enumerate(zip(a, b)):
            walk(x, y, f"{path}[{i}]", rtol, out, counts)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        counts["numbers"] += 1
        if math.isnan(a) and math.isnan(b):
            return
        if a != b:
            counts["numbers_not_bitwise"] += 1
            counts["largest"] = max(counts["largest"], abs(a - b) / max(abs(a), abs(b), 1e-300))
        if not math.isclose(a, b, rel_tol=rtol, abs_tol=0.0) and not (abs(a) < 1e-300 and abs(b) < 1e-300):
            out.append((path, a, b))
    else:
        counts["other"] += 1
        if a != b:
            out.append((path, a, b))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--rtol", type=float, default=1e-9)
    args = ap.parse_args()
    a, b = (json.load(open(p)) for p in (args.before, args.after))
    order = [c["id"] for c in a.get("claims", [])], [c["id"] for c in b.get("claims", [])]
    print(f"claims in the same order: {order[0] == order[1]}")
    a, b = ({**r, "claims": {c["id"]: c for c in r.get("claims", [])}} for r in (a, b))    # compared by id
    out, counts = [], {"numbers": 0, "numbers_not_bitwise": 0, "largest": 0.0, "other": 0}
    walk(a, b, "", args.rtol, out, counts)
    va = {k: c["verdict"] for k, c in a["claims"].items()}
    vb = {k: c["verdict"] for k, c in b["claims"].items()}
    for path, x, y in out:
        print(f"differs: {path}: {x!r} -> {y!r}")
    print(f"{len(va)} claims before, {len(vb)} after, verdicts identical: {va == vb}; {counts['numbers']} numbers, "
          f"{counts['numbers_not_bitwise']} not bit-identical, largest relative difference {counts['largest']:.2e}, "
          f"{len(out)} differences beyond rtol {args.rtol:g} (texts compared exactly: {counts['other']})")
    return 1 if out else 0


if __name__ == "__main__":
    sys.exit(main())
